// envmap's one error type. Library functions throw Error for every failure they report
// (bad input file, size that does not fit a layout, unwritable output); they never return
// error codes and never print. What a failure means to a process (its exit status) is the
// caller's decision: the CLI maps the kinds to exit codes (tools/envmap.cpp).
#pragma once

#include <stdexcept>
#include <string>

namespace envmap {

enum class ErrorKind {
    Usage,   // the request itself is wrong: unknown layout, bad option value
    Input,   // an input file is missing, unreadable, corrupt or not an environment map
    Output,  // an output cannot be written
};

class Error : public std::runtime_error {
  public:
    Error(ErrorKind kind, const std::string& what) : std::runtime_error(what), kind_(kind) {}
    ErrorKind kind() const { return kind_; }

  private:
    ErrorKind kind_;
};

}  // namespace envmap
