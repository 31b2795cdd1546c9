#include "test_support.h"

#include <filesystem>

namespace envmap::test {

std::vector<Vec3> randomDirections(size_t n, unsigned seed) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    std::vector<Vec3> out;
    out.reserve(n);
    while (out.size() < n) {
        double a = u(rng), b = u(rng), s = a * a + b * b;
        if (s >= 1.0) continue;
        double k = 2.0 * std::sqrt(1.0 - s);
        out.push_back({a * k, b * k, 1.0 - 2.0 * s});
    }
    return out;
}

std::vector<LayoutSpec> everyLayoutSpec(int n) {
    std::vector<LayoutSpec> v;
    for (LayoutKind k : allLayoutKinds()) {
        if (k == LayoutKind::Cube) {
            for (auto a :
                 {CubeArrangement::HCross, CubeArrangement::VCross, CubeArrangement::HStrip,
                  CubeArrangement::VStrip, CubeArrangement::Grid3x2, CubeArrangement::OpenEXR})
                v.push_back(LayoutSpec::withSize(
                    k, n, a == CubeArrangement::OpenEXR ? Convention::OpenEXR : Convention::GL, a));
            v.push_back(LayoutSpec::withSize(k, n, Convention::HDRShop, CubeArrangement::VCross));
            v.push_back(LayoutSpec::withSize(k, n, Convention::ThreeJS, CubeArrangement::HStrip));
        } else if (k == LayoutKind::LatLong) {
            for (auto c : {Convention::GL, Convention::OpenEXR, Convention::Blender,
                           Convention::ThreeJS, Convention::LegacyGL, Convention::LegacyZUp})
                v.push_back(LayoutSpec::withSize(k, n, c));
        } else if (k == LayoutKind::MirrorBall) {
            v.push_back(LayoutSpec::withSize(k, n));
            v.push_back(LayoutSpec::withSize(k, n, Convention::FFmpeg));
        } else {
            v.push_back(LayoutSpec::withSize(k, n));
        }
    }
    return v;
}

std::string sharedPath(const std::string& rel) {
    std::filesystem::path p = std::filesystem::path(ENVMAP_SHARED_DIR) / rel;
    return std::filesystem::exists(p) ? p.string() : std::string();
}

bool haveShared() {
    return std::filesystem::exists(std::filesystem::path(ENVMAP_SHARED_DIR) / "maps");
}

}  // namespace envmap::test
