#include <envmap/io/face_patterns.h>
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
    byName_.emplace(canonicalName(path), path);
    struct stat st {};
    if (::stat(path.c_str(), &st) == 0)
        byInode_.emplace(std::make_pair(st.st_dev, st.st_ino), path);
}

std::string InputFiles::find(const std::string& output) const {
    if (byName_.empty()) return "";
    if (auto it = byName_.find(canonicalName(output)); it != byName_.end()) return it->second;
    struct stat st {};
    if (::stat(output.c_str(), &st) == 0)
        if (auto it = byInode_.find({st.st_dev, st.st_ino}); it != byInode_.end())
            return it->second;
    return "";
}

}  // namespace envmap
