// libFuzzer target: bytes -> an image file -> read -> detect the layout -> resample to a
// tiny cube. Every input must end in success or in envmap::Error: no crash, no hang, no
// sanitizer report. Build: see fuzz/README.md.
#include <envmap/core/error.h>
#include <envmap/core/resample.h>
#include <envmap/tasks/convert.h>
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstring>
#include <string>

namespace {

// OpenImageIO picks a reader by extension first; name the file by its magic number.
const char* extensionFor(const uint8_t* d, size_t n) {
    if (n >= 4 && d[0] == 0x76 && d[1] == 0x2f && d[2] == 0x31 && d[3] == 0x01) return ".exr";
    if (n >= 2 && d[0] == '#' && d[1] == '?') return ".hdr";
    if (n >= 4 && d[0] == 0x89 && d[1] == 'P' && d[2] == 'N' && d[3] == 'G') return ".png";
    if (n >= 2 && d[0] == 'P' && (d[1] == 'F' || d[1] == 'f')) return ".pfm";
    if (n >= 4 && d[0] == 0xAB && d[1] == 'K' && d[2] == 'T' && d[3] == 'X') return ".ktx2";
    if (n >= 4 && std::memcmp(d, "DDS ", 4) == 0) return ".dds";
    return ".exr";
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    static const std::string dir = [] {
        const char* t = std::getenv("TMPDIR");
        return std::string(t && *t ? t : "/tmp");
    }();
    const std::string path =
        dir + "/envmap-fuzz-" + std::to_string(::getpid()) + extensionFor(data, size);
    FILE* f = std::fopen(path.c_str(), "wb");
    if (!f) return 0;
    std::fwrite(data, 1, size, f);
    std::fclose(f);
    try {
        envmap::Detection det;
        envmap::FileInfo info;
        // A small budget keeps absurd headers from allocating (the budget is checked before
        // any pixel buffer exists).
        envmap::Image img = envmap::readEnvironment(path, {}, size_t(64) << 20, &det, &info);
        envmap::handleNonFinite(img, envmap::NanPolicy::Zero);
        auto from = envmap::makeLayout(det.spec);
        auto to = envmap::makeLayout(envmap::LayoutSpec::withSize(envmap::LayoutKind::Cube, 4));
        envmap::ResampleOptions o;
        o.threads = 1;
        envmap::resample(img, *from, *to, o);
    } catch (const envmap::Error&) {
    }
    std::remove(path.c_str());
    return 0;
}
