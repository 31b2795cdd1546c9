// Batch manifests: the JSON form of the to-X subcommands' options (schema in
// docs/batch.md), translated into jobs by the same translation as the command line
// (convert_args.h).
#pragma once

#include <envmap/tasks/batch.h>

#include <string>
#include <vector>

namespace envmap {

// Parses and validates a manifest; every error names the manifest, the job and the field.
// Throws Error(Usage).
std::vector<BatchJob> loadManifest(const std::string& path);

}  // namespace envmap
