// `envmap prefilter` and `envmap brdf-lut` as file tasks: a GGX-prefiltered chain of a map
// (prefilter.h), one file per level, and the split-sum BRDF table.
#pragma once

#include <envmap/core/brdf_lut.h>
#include <envmap/core/prefilter.h>
#include <envmap/tasks/irradiance.h>
#include <envmap/tasks/pipeline.h>

#include <string>
#include <vector>

namespace envmap {

// FileOptions::output holds "{level}", replaced by 0, 1, ... (one file per level, in
// `layout` at size max(1, size >> level)); with one level it may be a plain file name. A
// .ktx2 / .dds output is one texture file holding every level as its mip chain.
struct PrefilterFileOptions : FileOptions {
    LayoutSpec layout = LayoutSpec::withSize(LayoutKind::Cube, 256);
    int size = 256;
    PrefilterOptions prefilter;
    // Where to write the spherical-harmonic coefficients of level 0 and the irradiance
    // they give (irradiance.h's JSON) ("" = nowhere), and their order.
    std::string shJson;
    int shOrder = 3;
};

struct PrefilterReport {
    Detection source;
    std::vector<LayoutSpec> levels;
    std::vector<double> roughness;
    std::vector<std::string> outputs;
    TexelFormat texelFormat = TexelFormat::Auto;  // of a .ktx2 / .dds output
    ShCoefficients radianceSH, irradianceSH;      // with shJson
    double secondsRead = 0, secondsPrefilter = 0, secondsSH = 0, secondsWrite = 0;
};

// Throws Error; on failure nothing is written.
PrefilterReport prefilterFile(const PrefilterFileOptions& options);

struct BrdfLutReport {
    std::string holds;  // what the table holds, as its "envmap:brdfLut" attribute says
};

// brdfLut(options) written as an image (float where the format holds it; R = A, G = B,
// B = A + B) with what it holds in its "envmap:brdfLut" attribute. Throws Error.
BrdfLutReport writeBrdfLut(const std::string& path, const BrdfLutOptions& options,
                           const WriteOptions& write);

}  // namespace envmap
