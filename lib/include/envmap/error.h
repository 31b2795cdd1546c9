// envmap's one error type. Library functions throw Error for every failure they report
// (bad input file, size that does not fit a layout, unwritable output); they never return
// error codes and never print. The CLI catches it, prints "envmap: <what>" on one line and
// exits with the code below.
#pragma once

#include <stdexcept>
#include <string>

namespace envmap {

enum class ErrorKind {
    Usage = 2,   // the request itself is wrong: unknown layout, bad option value
    Input = 1,   // an input file is missing, unreadable, corrupt or not an environment map
    Output = 1,  // an output cannot be written
};

class Error : public std::runtime_error {
  public:
    Error(ErrorKind kind, const std::string& what) : std::runtime_error(what), kind_(kind) {}
    ErrorKind kind() const { return kind_; }
    int exitCode() const { return static_cast<int>(kind_); }

  private:
    ErrorKind kind_;
};

}  // namespace envmap
