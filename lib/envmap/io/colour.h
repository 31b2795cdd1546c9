// Colour transforms through OpenColorIO, applied to the first three channels (alpha and
// extra channels are left alone).
//
// Built-in handling without a config: 8- and 16-bit integer files are sRGB-encoded, so
// they are decoded to linear on input and encoded on output, with the exact sRGB curve
// (IEC 61966-2-1) as OpenColorIO's ExponentWithLinearTransform (gamma 2.4, offset 0.055)
// on a raw config. Float files are taken as linear.
#pragma once

#include <envmap/core/image.h>

#include <string>

namespace envmap {

void srgbToLinear(Image& img);
void linearToSrgb(Image& img);

// Converts between two colour spaces of an OpenColorIO config: `configPath`, or $OCIO when
// empty. Throws Error(Usage) when there is no config or a space is unknown.
void convertColourSpace(Image& img, const std::string& from, const std::string& to,
                        const std::string& configPath);

}  // namespace envmap
