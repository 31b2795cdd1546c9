// Tone mapping of linear HDR colour to [0, 1] for 8- and 16-bit outputs (before sRGB
// encoding). Applied to the first three channels; alpha and extra channels untouched.
//   clamp     min(max(x, 0), 1): exact below 1, the sun and highlights saturate;
//   reinhard  luminance L -> L / (1 + L) (Reinhard et al. 2002, eq. 3), hue kept;
//   filmic    the ACES filmic curve as fitted by Narkowicz (2015),
//             x (2.51 x + 0.03) / (x (2.43 x + 0.59) + 0.14), per channel.
#pragma once

#include <envmap/core/image.h>

#include <optional>
#include <string>

namespace envmap {

enum class ToneMap { None, Clamp, Reinhard, Filmic };

const char* toneMapName(ToneMap t);  // "none", "clamp", "reinhard", "filmic"
std::optional<ToneMap> parseToneMap(const std::string& name);
std::vector<std::string> toneMapNames();

// Maps one linear value (per channel curves) or, for reinhard, scales an RGB triple.
void toneMapRgb(ToneMap t, float* rgb);
void toneMap(Image& img, ToneMap t);

}  // namespace envmap
