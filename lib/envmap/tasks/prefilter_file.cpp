#include <envmap/core/detail/stopwatch.h>
#include <envmap/core/error.h>
#include <envmap/io/face_patterns.h>
#include <envmap/tasks/prefilter_file.h>

#include <chrono>
#include <cstdio>
#include <filesystem>

namespace envmap {

PrefilterReport prefilterFile(const PrefilterFileOptions& given) {
    PrefilterFileOptions o = given;
    o.write = guardingInputs(o.write, {o.input});
    PrefilterReport rep;
    if (o.size < 1) throw Error(ErrorKind::Usage, "the size must be positive");
    const bool texture = isTextureOutput(o.output);
    LayoutSpec level0 =
        LayoutSpec::withSize(o.layout.kind, o.size, o.layout.convention, o.layout.arrangement);
    if (texture) {
        level0 = textureLayout(level0, o.output);
        level0 = LayoutSpec::withSize(level0.kind, o.size, level0.convention, level0.arrangement);
    }
    rep.levels = prefilterLevels(level0, o.prefilter.levels);
    const int n = static_cast<int>(rep.levels.size());
    if (texture && o.output.find("{level}") != std::string::npos)
        throw Error(ErrorKind::Usage,
                    o.output + ": a texture file holds every level; drop {level}");
    if (!texture && n > 1 && o.output.find("{level}") == std::string::npos)
        throw Error(ErrorKind::Usage, o.output + ": " + std::to_string(n) +
                                          " levels need {level} in the output name");
    std::vector<std::string> paths;
    for (int k = 0; k < n; ++k) {
        const std::string path = expandPattern(o.output, "level", std::to_string(k));
        if (!texture || k == 0)
            for (const std::string& f : outputFiles(path, level0.kind)) paths.push_back(f);
        checkImageBudget(rep.levels[k].width, rep.levels[k].height, 4, o.maxBytes, path);
    }
    if (o.shOrder < 1 || o.shOrder > kMaxShOrder)
        throw Error(ErrorKind::Usage, "the SH order must be 1 to " + std::to_string(kMaxShOrder));
    if (!o.shJson.empty()) paths.push_back(o.shJson);
    checkOutputPaths(paths, o.write);

    auto t0 = std::chrono::steady_clock::now();
    PreparedSource src = prepareSource(o);
    rep.source = src.detection;
    auto from = makeLayout(src.spec);
    rep.secondsRead = detail::secondsSince(t0);

    auto t1 = std::chrono::steady_clock::now();
    if (o.progress && !o.prefilter.progress)
        o.prefilter.progress = [&o](double f) { o.progress("prefiltering", f); };
    std::vector<Image> chain = prefilterGGX(std::move(src.image), *from, level0, o.prefilter);
    rep.secondsPrefilter = detail::secondsSince(t1);

    // Spherical harmonics of level 0 (the area-filtered map at the chain's finest size):
    // exact texel solid angles as irradiance.h's, at a fraction of the full-resolution cost.
    std::string shText;
    if (!o.shJson.empty()) {
        auto t = std::chrono::steady_clock::now();
        IrradianceReport ir;
        ir.source = src.detection;
        ir.sourceSpec = src.spec;
        ir.channels = chain[0].channelNames;
        ir.radiance =
            projectSH(chain[0], *makeLayout(rep.levels[0]), o.shOrder, o.prefilter.threads);
        ir.irradiance = irradianceSH(ir.radiance);
        ir.computedFrom = "prefilter level 0: " + rep.levels[0].describe();
        rep.radianceSH = ir.radiance;
        rep.irradianceSH = ir.irradiance;
        shText = toJson(ir, o.input) + "\n";
        rep.secondsSH = detail::secondsSince(t);
    }

    auto t2 = std::chrono::steady_clock::now();
    std::string roughnessList;
    for (int k = 0; k < n; ++k) {
        Image& img = chain[k];
        const double r = roughnessOfLevel(k, n);
        rep.roughness.push_back(r);
        tagLayout(img, rep.levels[k]);
        img.metadata["envmap:prefilter"] = "ggx split-sum (n = v = r), Karis 2013";
        img.metadata["envmap:level"] = std::to_string(k);
        img.metadata["envmap:levels"] = std::to_string(n);
        char buf[32];
        std::snprintf(buf, sizeof buf, "%.6g", r);
        img.metadata["envmap:roughness"] = buf;
        roughnessList += (k ? "," : "") + std::string(buf);
        img.metadata["envmap:roughnessMapping"] = "linear: level / (levels - 1); alpha = r^2";
        img.metadata["Software"] = "envmap prefilter";
    }
    // The chain is one output: every file is finished before any replaces what was there,
    // so a failure (a full disk at the last level) leaves the previous chain whole.
    OutputGroup group;
    o.write.group = &group;
    if (!o.shJson.empty()) writeTextFile(o.shJson, shText, o.write);
    if (texture) {
        // One file: the per-level attributes become the chain's (KTX2 key/value data).
        chain[0].metadata.erase("envmap:level");
        chain[0].metadata.erase("envmap:roughness");
        chain[0].metadata["envmap:roughnessPerLevel"] = roughnessList;
        rep.texelFormat = writeTextureOutput(chain, o, level0.kind);
    }
    // Progress: the chain's texels written, the files one after the other.
    double texels = 0, texelsBefore = 0;
    for (const LayoutSpec& l : rep.levels) texels += double(l.width) * l.height;
    for (int k = 0; k < n && !texture; ++k) {
        FileOptions fo = o;
        fo.output = expandPattern(o.output, "level", std::to_string(k));
        const double share = double(rep.levels[k].width) * rep.levels[k].height / texels;
        if (o.progress)
            fo.progress = [&o, share, before = texelsBefore / texels](const char* step, double f) {
                o.progress(step, before + share * f);
            };
        texelsBefore += share * texels;
        writeOutput(chain[k], fo, src.info.type, src.integerFile(), o.toneMap, level0.kind);
    }
    group.commit();
    rep.secondsWrite = detail::secondsSince(t2);
    rep.outputs = paths;
    return rep;
}

BrdfLutReport writeBrdfLut(const std::string& path, const BrdfLutOptions& options,
                           const WriteOptions& write) {
    checkOutput(path, write);
    Image lut = brdfLut(options);
    BrdfLutReport r;
    r.holds = std::string(
                  "split-sum scale A (R), bias B (G) and directional albedo A + B (B, for "
                  "multiscatter compensation); x = n.v, y = roughness, row 0 first; GGX alpha = "
                  "r^2, Schlick Fresnel (Karis 2013); ") +
              (options.visibility == SmithVisibility::Separable
                   ? "separable Smith, k = alpha / 2 (Karis 2013)"
                   : "height-correlated Smith (Heitz 2014)");
    lut.metadata["envmap:brdfLut"] = r.holds;
    lut.metadata["Software"] = "envmap brdf-lut";
    WriteOptions wo = write;
    wo.sourceType = PixelType::Float;  // Auto: float where the format holds it
    writeImage(path, lut, wo);
    return r;
}

}  // namespace envmap
