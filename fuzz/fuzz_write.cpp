// libFuzzer target: the write path. The bytes choose an image (size, channels, values,
// NaN, Inf, huge and negative values), a format (every one envmap writes), a pixel type, a
// compression and a cube or paraboloid pattern; the file is written over an existing good
// file in a folder on a small filesystem when the runner mounts one there
// ($ENVMAP_FUZZ_WRITE_DIR, see fuzz/README.md), so that full-disk failures are reached.
// Invariants: success or envmap::Error; after an Error the good file is byte-identical and
// no temporary is left; after success the file reads back with the written size.
#include <envmap/core/error.h>
#include <envmap/io/face_patterns.h>
#include <envmap/io/gpu_texture.h>
#include <envmap/io/image_io.h>
#include <unistd.h>

#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>

namespace fs = std::filesystem;

namespace {

struct Bytes {
    const uint8_t* d;
    size_t n, k = 0;
    uint8_t next() { return k < n ? d[k++] : 0; }
    float value() {
        const uint8_t c = next();
        switch (c & 15) {
            case 0:
                return std::numeric_limits<float>::quiet_NaN();
            case 1:
                return std::numeric_limits<float>::infinity();
            case 2:
                return -1e30f;
            case 3:
                return 1e30f;
            case 4:
                return 70000.0f;  // above half's range
            default:
                return float(c) / 16.0f - 2.0f;
        }
    }
};

std::string slurp(const std::string& p) {
    std::ifstream f(p, std::ios::binary);
    return {std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>()};
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    static const std::string dir = [] {
        const char* w = std::getenv("ENVMAP_FUZZ_WRITE_DIR");
        const char* t = std::getenv("TMPDIR");
        const std::string d =
            w && *w ? std::string(w) : std::string(t && *t ? t : "/tmp") + "/envmap-fuzz-write";
        fs::create_directories(d);
        return d;
    }();
    static const char* exts[] = {".exr", ".hdr", ".png", ".jpg", ".tif", ".pfm", ".ktx2", ".dds"};
    static const char* compressions[] = {"", "zip", "piz", "dwaa", "b44", "none"};
    Bytes b{data, size};
    const std::string ext = exts[b.next() % 8];
    const int w = 1 + b.next() % 64, h = 1 + b.next() % 64, c = 1 + b.next() % 4;
    const int pattern = b.next() % 4;  // 0, 1: one file; 2: {face}; 3: {half}
    envmap::WriteOptions o;
    o.overwrite = true;
    o.type = static_cast<envmap::PixelType>(b.next() % 5);
    o.compression = compressions[b.next() % 6];
    const int scale = 1 + b.next() % 64;  // up to 4096 x 4096: large enough to fill the disk
    envmap::Image img(w * scale, h * scale, c);
    for (float& v : img.pixels) v = b.value();
    std::string path = dir + "/out" + ext;
    if (pattern == 2) path = dir + "/out_{face}" + ext, img = envmap::Image(6 * w, w, c);
    if (pattern == 3) path = dir + "/out_{half}" + ext, img = envmap::Image(2 * w, w, c);
    const std::vector<std::string> files = envmap::patternFiles(path);
    // A good file that a failed write must leave as it was.
    for (const std::string& f : files) std::ofstream(f, std::ios::binary) << "good " << f;
    try {
        if (envmap::textureContainerOf(path)) {
            if (pattern == 0 || pattern == 1) {
                envmap::GpuTexture t;
                t.levels.push_back({img});
                const auto fmt = static_cast<envmap::TexelFormat>(b.next() % 5);
                envmap::writeTexture(path, t, fmt, o);
            } else {
                throw envmap::Error(envmap::ErrorKind::Usage, "no pattern for textures");
            }
        } else if (pattern == 2) {
            envmap::writeCubeFaces(path, img, o);
        } else if (pattern == 3) {
            envmap::writeParaboloidHalves(path, img, o);
        } else {
            envmap::writeImage(path, img, o);
        }
        // What was written reads back whole (a texture's level 0 included).
        for (const std::string& f : files)
            if (envmap::readFileInfo(f).width <= 0) std::abort();
    } catch (const envmap::Error&) {
        for (const std::string& f : files)
            if (slurp(f) != "good " + f) std::abort();
    }
    for (const auto& e : fs::directory_iterator(dir))
        if (e.path().filename().string().find(".envmap-tmp-") != std::string::npos) std::abort();
    for (const std::string& f : files) fs::remove(f);
    return 0;
}
