#include <envmap/core/detail/name_table.h>
#include <envmap/core/parallel.h>
#include <envmap/core/tonemap.h>

#include <algorithm>
#include <cmath>

namespace envmap {

namespace {
constexpr Named<ToneMap> kToneMaps[] = {{ToneMap::None, "none"},
                                        {ToneMap::Clamp, "clamp"},
                                        {ToneMap::Reinhard, "reinhard"},
                                        {ToneMap::Filmic, "filmic", {"aces"}}};
}  // namespace

const char* toneMapName(ToneMap t) {
    return nameIn(kToneMaps, t);
}
std::optional<ToneMap> parseToneMap(const std::string& name) {
    return parseIn(kToneMaps, name);
}
std::vector<std::string> toneMapNames() {
    return namesIn(kToneMaps);
}

void toneMapRgb(ToneMap t, float* c) {
    auto clamp01 = [](float x) { return std::isnan(x) ? 0.0f : std::clamp(x, 0.0f, 1.0f); };
    switch (t) {
        case ToneMap::None:
            return;
        case ToneMap::Clamp:
            break;
        case ToneMap::Reinhard: {
            // Rec. 709 luminance.
            const float L = 0.2126f * c[0] + 0.7152f * c[1] + 0.0722f * c[2];
            if (L > 0) {
                const float s = 1.0f / (1.0f + L);
                for (int k = 0; k < 3; ++k) c[k] *= s;
            }
            break;
        }
        case ToneMap::Filmic:
            for (int k = 0; k < 3; ++k) {
                const float x = std::max(c[k], 0.0f);
                c[k] = x * (2.51f * x + 0.03f) / (x * (2.43f * x + 0.59f) + 0.14f);
            }
            break;
    }
    for (int k = 0; k < 3; ++k) c[k] = clamp01(c[k]);
}

void toneMap(Image& img, ToneMap t) {
    if (t == ToneMap::None || img.channels < 3) return;
    parallelFor(img.height, 0, [&](int j) {
        for (int i = 0; i < img.width; ++i) toneMapRgb(t, img.at(i, j));
    });
}

}  // namespace envmap
