#include <envmap/io/image_io.h>
#include <envmap/io/input_files.h>
#include <sys/stat.h>

#include <filesystem>

namespace fs = std::filesystem;
namespace envmap {

namespace {

std::string canonicalName(const std::string& path) {
    std::error_code ec;
    const fs::path p = fs::weakly_canonical(fs::absolute(path, ec), ec);
    return ec ? fs::absolute(path).lexically_normal().string() : p.string();
}

// Every name a {face} pattern may be read under (readCubeFaces' alternatives).
std::vector<std::string> candidateFiles(const std::string& path) {
    if (!isFacePattern(path)) return patternFiles(path);
    std::vector<std::string> v;
    for (const char* face : {"px",   "nx",   "py",   "ny", "pz", "nz", "posx", "negx", "posy",
                             "negy", "posz", "negz", "+x", "-x", "+y", "-y",   "+z",   "-z",
                             "PX",   "NX",   "PY",   "NY", "PZ", "NZ", "POSX", "NEGX", "POSY",
                             "NEGY", "POSZ", "NEGZ", "+X", "-X", "+Y", "-Y",   "+Z",   "-Z"})
        v.push_back(expandPattern(path, "face", face));
    return v;
}

}  // namespace

void InputFiles::add(const std::string& path) {
    if (path.empty()) return;
    for (const std::string& p : candidateFiles(path)) addOne(p);
}

void InputFiles::add(const std::vector<std::string>& paths) {
    for (const std::string& p : paths) add(p);
}

void InputFiles::addOne(const std::string& path) {
    Entry e;
    e.path = path;
    e.canonical = canonicalName(path);
    struct stat st {};
    if (::stat(path.c_str(), &st) == 0) {
        e.exists = true;
        e.dev = st.st_dev;
        e.ino = st.st_ino;
    }
    entries_.push_back(std::move(e));
}

std::string InputFiles::find(const std::string& output) const {
    if (entries_.empty()) return "";
    const std::string canonical = canonicalName(output);
    struct stat st {};
    const bool exists = ::stat(output.c_str(), &st) == 0;
    for (const Entry& e : entries_) {
        if (e.canonical == canonical) return e.path;
        if (exists && e.exists && e.dev == st.st_dev && e.ino == st.st_ino) return e.path;
    }
    return "";
}

}  // namespace envmap
