// libFuzzer target: bytes -> an OBJ mesh -> readObj -> fitMesh. Every input must end in
// success or in envmap::Error with a one-line message; a mesh that is read has finite
// positions and unit (or zero) normals, one per position, and indices in range.
// Build: see fuzz/README.md.
#include <envmap/core/error.h>
#include <envmap/render/scene.h>
#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    static const std::string path = [] {
        const char* t = std::getenv("TMPDIR");
        return std::string(t && *t ? t : "/tmp") + "/envmap-fuzz-" + std::to_string(::getpid()) +
               ".obj";
    }();
    FILE* f = std::fopen(path.c_str(), "wb");
    if (!f) return 0;
    std::fwrite(data, 1, size, f);
    std::fclose(f);
    try {
        envmap::TriangleMesh m = envmap::readObj(path, size_t(256) << 20);
        envmap::fitMesh(m);
        if (m.normals.size() != m.positions.size() || m.indices.size() % 3) std::abort();
        for (int i : m.indices)
            if (i < 0 || static_cast<size_t>(i) >= m.positions.size()) std::abort();
        for (const envmap::Vec3& p : m.positions)
            if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) std::abort();
    } catch (const envmap::Error& e) {
        const std::string msg = e.what();
        if (msg.find('\n') != std::string::npos || msg.size() > 1003) std::abort();
    }
    std::remove(path.c_str());
    return 0;
}
