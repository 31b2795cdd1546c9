// `envmap irradiance` as a file task: the spherical-harmonic coefficients of a map's
// radiance (spherical_harmonics.h), the irradiance they give, as JSON a shader can use,
// and optionally an irradiance map in any layout.
#pragma once

#include <envmap/core/spherical_harmonics.h>
#include <envmap/tasks/pipeline.h>

#include <string>
#include <vector>

namespace envmap {

// FileOptions::output is the irradiance map ("" = none), written in `mapLayout` at
// `mapSize` (LayoutSpec::withSize); its texels hold E(n) / pi at their centre direction:
// the radiance a white Lambertian surface of normal n reflects.
struct IrradianceOptions : FileOptions {
    int order = 3;
    std::string json;  // where to write the coefficients ("" = nowhere)
    LayoutSpec mapLayout = LayoutSpec::withSize(LayoutKind::Cube, 32);
    int mapSize = 32;
    // The map: the exact cosine convolution (irradiance_map.h), or the SH series of `order`
    // evaluated per texel (what a shader that takes the coefficients computes).
    bool mapFromSH = false;
    int threads = 0;
};

struct IrradianceReport {
    Detection source;
    LayoutSpec sourceSpec;  // as read, with FileOptions::rotate
    size_t nonFinite = 0;
    std::vector<std::string> channels;
    ShCoefficients radiance, irradiance;
    std::vector<std::string> outputs;  // the map's files and the JSON, as written
    std::string computedFrom;          // written into the JSON when set
};

// Throws Error; on failure nothing is written.
IrradianceReport irradianceFile(const IrradianceOptions& options);

// The JSON written by irradianceFile: basis, normalisation, frame, the source's convention,
// radiance and irradiance coefficients per channel.
std::string toJson(const IrradianceReport& r, const std::string& input);
std::string toText(const IrradianceReport& r);

}  // namespace envmap
