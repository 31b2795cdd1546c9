#include <envmap/core/detail/name_table.h>
#include <envmap/core/non_finite.h>

#include <cmath>
#include <vector>

namespace envmap {

namespace {
constexpr Named<NanPolicy> kNanPolicies[] = {{NanPolicy::Keep, "keep"},
                                             {NanPolicy::Zero, "zero"},
                                             {NanPolicy::Neighbors, "neighbors", {"neighbours"}}};
}  // namespace

const char* nanPolicyName(NanPolicy p) {
    return nameIn(kNanPolicies, p);
}
std::optional<NanPolicy> parseNanPolicy(const std::string& n) {
    return parseIn(kNanPolicies, n);
}
std::vector<std::string> nanPolicyNames() {
    return namesIn(kNanPolicies);
}

size_t handleNonFinite(Image& img, NanPolicy policy) {
    size_t bad = 0;
    const int nc = img.channels;
    std::vector<char> badTexel(static_cast<size_t>(img.width) * img.height, 0);
    for (int j = 0; j < img.height; ++j)
        for (int i = 0; i < img.width; ++i) {
            const float* p = img.at(i, j);
            for (int c = 0; c < nc; ++c)
                if (!std::isfinite(p[c])) {
                    badTexel[size_t(j) * img.width + i] = 1;
                    ++bad;
                    break;
                }
        }
    if (policy == NanPolicy::Keep || bad == 0) return bad;
    // Neighbour means read the texels as they were before any replacement.
    const Image before = policy == NanPolicy::Neighbors ? img : Image();
    for (int j = 0; j < img.height; ++j)
        for (int i = 0; i < img.width; ++i) {
            if (!badTexel[size_t(j) * img.width + i]) continue;
            float* p = img.at(i, j);
            for (int c = 0; c < nc; ++c) {
                if (std::isfinite(p[c])) continue;
                double sum = 0;
                int n = 0;
                if (policy == NanPolicy::Neighbors) {
                    // Mean of the finite values in the 3x3 neighbourhood (image-space; a
                    // replacement for a few bad texels, not an inpainting).
                    for (int dj = -1; dj <= 1; ++dj)
                        for (int di = -1; di <= 1; ++di) {
                            const int x = i + di, y = j + dj;
                            if (x < 0 || y < 0 || x >= img.width || y >= img.height) continue;
                            const float v = before.at(x, y)[c];
                            if (std::isfinite(v)) sum += v, ++n;
                        }
                }
                p[c] = n ? static_cast<float>(sum / n) : 0.0f;
            }
        }
    return bad;
}

}  // namespace envmap
