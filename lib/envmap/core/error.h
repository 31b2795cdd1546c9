// envmap's one error type. Library functions throw Error for every failure they report
// (bad input file, size that does not fit a layout, unwritable output); they never return
// error codes and never print. What a failure means to a process (its exit status, which
// option to suggest) is the caller's decision: the CLI maps kinds to exit codes and
// remedies to its own flags (tools/, frontend/messages.h).
#pragma once

#include <algorithm>
#include <stdexcept>
#include <string>

namespace envmap {

enum class ErrorKind {
    Usage,   // the request itself is wrong: unknown layout, bad option value
    Input,   // an input file is missing, unreadable, corrupt or not an environment map
    Output,  // an output cannot be written
};

// The setting of the request that would change the outcome, when there is one; messages
// do not name it, so that each front end can name it in its own vocabulary.
enum class Remedy {
    None,
    Overwrite,     // the output exists (WriteOptions::overwrite)
    MemoryBudget,  // an image is over the memory budget (maxBytes)
    SourceLayout,  // the input's layout cannot be detected (LayoutHints::kind)
    OcioConfig,    // a colour space was named but no OpenColorIO config is known
    NonFinite,     // the source holds NaN or infinity (NanPolicy, or another filter)
};

// A message as one printable line: control bytes (a file's attribute names and values
// can hold terminal escapes) become \xHH, and more than 1000 bytes are cut.
inline std::string printableLine(const std::string& text) {
    constexpr size_t kMaxBytes = 1000;
    std::string out;
    out.reserve(std::min(text.size(), kMaxBytes) + 8);
    for (const char ch : text) {
        if (out.size() >= kMaxBytes) {
            out += "...";
            break;
        }
        const auto c = static_cast<unsigned char>(ch);
        if (c >= 0x20 && c != 0x7f) {
            out += ch;
        } else if (c == '\n' || c == '\r' || c == '\t') {
            out += ' ';
        } else {
            static const char hex[] = "0123456789abcdef";
            out += "\\x";
            out += hex[c >> 4];
            out += hex[c & 15];
        }
    }
    return out;
}

class Error : public std::runtime_error {
  public:
    Error(ErrorKind kind, const std::string& what, Remedy remedy = Remedy::None)
        : std::runtime_error(printableLine(what)), kind_(kind), remedy_(remedy) {}
    ErrorKind kind() const { return kind_; }
    Remedy remedy() const { return remedy_; }

  private:
    ErrorKind kind_;
    Remedy remedy_;
};

}  // namespace envmap
