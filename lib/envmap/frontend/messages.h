// Error messages in the front ends' vocabulary: the library's messages name no option, and
// an Error's Remedy (error.h) says which setting would change the outcome; this names it
// the way the user gives it, a command-line flag or a manifest field.
#pragma once

#include <envmap/core/error.h>

#include <string>

namespace envmap {

enum class Vocabulary { CommandLine, Manifest };

// e.what() followed by its remedy, e.g. "out.exr: exists (use --force to replace it)".
std::string describe(const Error& e, Vocabulary vocabulary = Vocabulary::CommandLine);

}  // namespace envmap
