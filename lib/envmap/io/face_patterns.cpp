#include <envmap/core/error.h>
#include <envmap/io/face_patterns.h>

#include <algorithm>
#include <array>
#include <filesystem>
#include <string>
#include <vector>

namespace fs = std::filesystem;

namespace envmap {

bool isFacePattern(const std::string& p) {
    return p.find("{face}") != std::string::npos;
}
bool isHalfPattern(const std::string& p) {
    return p.find("{half}") != std::string::npos;
}

std::vector<std::string> patternFiles(const std::string& p) {
    if (isFacePattern(p)) {
        std::vector<std::string> v;
        for (int f = 0; f < 6; ++f) v.push_back(expandPattern(p, "face", faceFileName(f)));
        return v;
    }
    if (isHalfPattern(p))
        return {expandPattern(p, "half", "front"), expandPattern(p, "half", "back")};
    return {p};
}

const char* faceFileName(int f) {
    static const char* names[6] = {"px", "nx", "py", "ny", "pz", "nz"};
    return f >= 0 && f < 6 ? names[f] : "?";
}

std::string expandPattern(const std::string& pattern, const std::string& token,
                          const std::string& value) {
    std::string out = pattern;
    const std::string t = "{" + token + "}";
    for (size_t pos; (pos = out.find(t)) != std::string::npos;) out.replace(pos, t.size(), value);
    return out;
}

namespace {
std::string findFaceFile(const std::string& pattern, int f) {
    static const char* alts[6][6] = {
        {"px", "posx", "+x", "PX", "POSX", "+X"}, {"nx", "negx", "-x", "NX", "NEGX", "-X"},
        {"py", "posy", "+y", "PY", "POSY", "+Y"}, {"ny", "negy", "-y", "NY", "NEGY", "-Y"},
        {"pz", "posz", "+z", "PZ", "POSZ", "+Z"}, {"nz", "negz", "-z", "NZ", "NEGZ", "-Z"}};
    std::error_code ec;
    for (const char* a : alts[f]) {
        std::string p = expandPattern(pattern, "face", a);
        if (fs::exists(p, ec)) return p;
    }
    throw Error(ErrorKind::Input, expandPattern(pattern, "face", faceFileName(f)) +
                                      ": no such file (also tried posx.. and +x.. face names)");
}

// Reads several files of one size into side-by-side cells of one image.
Image readSideBySide(const std::vector<std::string>& files, const ReadOptions& opt,
                     FileInfo* info) {
    Image out;
    for (size_t k = 0; k < files.size(); ++k) {
        FileInfo fi;
        ReadOptions one = opt;
        if (opt.progress)
            one.progress = [&opt, k, n = files.size()](double f) { opt.progress((k + f) / n); };
        Image part = readImage(files[k], one, &fi);
        if (k == 0) {
            if (part.width != part.height)
                throw Error(ErrorKind::Input, files[k] + ": " + std::to_string(part.width) + "x" +
                                                  std::to_string(part.height) + " is not square");
            out = Image(part.width * static_cast<int>(files.size()), part.height, part.channels,
                        part.channelNames);
            out.metadata = part.metadata;
            if (info) *info = fi;
        } else if (part.width != out.height || part.height != out.height ||
                   part.channels != out.channels) {
            throw Error(ErrorKind::Input, files[k] + ": " + std::to_string(part.width) + "x" +
                                              std::to_string(part.height) + "x" +
                                              std::to_string(part.channels) + " does not match " +
                                              files[0]);
        }
        for (int j = 0; j < part.height; ++j)
            std::copy(part.at(0, j), part.at(0, j) + size_t(part.width) * part.channels,
                      out.at(static_cast<int>(k) * part.width, j));
    }
    return out;
}
}  // namespace

Image readCubeFaces(const std::string& pattern, const ReadOptions& opt, FileInfo* info) {
    std::vector<std::string> files;
    for (int f = 0; f < 6; ++f) files.push_back(findFaceFile(pattern, f));
    return readSideBySide(files, opt, info);
}

void writeCubeFaces(const std::string& pattern, const Image& hstrip, const WriteOptions& opt) {
    std::vector<std::string> files;
    for (int f = 0; f < 6; ++f) files.push_back(expandPattern(pattern, "face", faceFileName(f)));
    writeSideBySide(files, hstrip, opt);
}

Image readParaboloidHalves(const std::string& pattern, const ReadOptions& opt, FileInfo* info) {
    return readSideBySide(
        {expandPattern(pattern, "half", "front"), expandPattern(pattern, "half", "back")}, opt,
        info);
}

void writeParaboloidHalves(const std::string& pattern, const Image& img, const WriteOptions& opt) {
    writeSideBySide(
        {expandPattern(pattern, "half", "front"), expandPattern(pattern, "half", "back")}, img,
        opt);
}

}  // namespace envmap
