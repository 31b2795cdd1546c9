#include <envmap/core/error.h>
#include <envmap/core/parallel.h>
#include <envmap/io/colour.h>
#include <envmap/io/face_patterns.h>
#include <envmap/tasks/pipeline.h>

#include <algorithm>
#include <filesystem>

namespace fs = std::filesystem;
namespace envmap {

Image readEnvironment(const std::string& path, const LayoutHints& hints, size_t maxBytes,
                      Detection* det, FileInfo* info, const std::function<void(double)>& progress) {
    ReadOptions ro;
    ro.maxBytes = maxBytes;
    ro.progress = progress;
    Image img;
    LayoutHints h = hints;
    if (isFacePattern(path)) {
        img = readCubeFaces(path, ro, info);
        h.kind = LayoutKind::Cube;
        h.arrangement = CubeArrangement::HStrip;
    } else if (isHalfPattern(path)) {
        img = readParaboloidHalves(path, ro, info);
        h.kind = LayoutKind::Paraboloid;
    } else {
        ro.checkSize = [&](int w, int hgt) { checkLayoutShape(w, hgt, path, h); };
        img = readImage(path, ro, info);
    }
    *det = detectLayout(img, path, h);
    return img;
}

Image readLinearEnvironment(const std::string& path, const LayoutHints& hints, size_t maxBytes,
                            const std::string& colourspaceIn, const std::string& ocioConfig,
                            Detection* det, FileInfo* info,
                            const std::function<void(double)>& progress) {
    Image img = readEnvironment(path, hints, maxBytes, det, info, progress);
    // The working space is the config's scene_linear role.
    if (!colourspaceIn.empty())
        convertColourSpace(img, colourspaceIn, "scene_linear", ocioConfig);
    else if (info->type == PixelType::UInt8 || info->type == PixelType::UInt16)
        srgbToLinear(img);
    return img;
}

PreparedSource prepareSource(const FileOptions& o) {
    PreparedSource s;
    // Colour: to scene-linear before any filtering.
    std::function<void(double)> reading;
    if (o.progress) reading = [&o](double f) { o.progress("reading", f); };
    s.image = readLinearEnvironment(o.input, o.from, o.maxBytes, o.colourspaceIn, o.ocioConfig,
                                    &s.detection, &s.info, reading);
    s.nonFinite = handleNonFinite(s.image, o.nan);
    applyExposure(s.image, o.exposure);
    s.spec = s.detection.spec;
    s.spec.orientation = o.rotate;
    return s;
}

std::vector<std::string> outputFiles(const std::string& path, LayoutKind kind) {
    if ((kind == LayoutKind::Cube && isFacePattern(path)) ||
        (kind == LayoutKind::Paraboloid && isHalfPattern(path)))
        return patternFiles(path);
    return {path};
}

WriteOptions guardingInputs(WriteOptions write, const std::vector<std::string>& inputs) {
    // A batch job's inputs are already the run's: no copy of its set per job.
    if (write.inputs && std::all_of(inputs.begin(), inputs.end(), [&](const std::string& in) {
            return in.empty() ||
                   (!isFacePattern(in) && !isHalfPattern(in) && !write.inputs->find(in).empty());
        }))
        return write;
    auto all =
        write.inputs ? std::make_shared<InputFiles>(*write.inputs) : std::make_shared<InputFiles>();
    all->add(inputs);
    write.inputs = std::move(all);
    return write;
}

void checkOutputPaths(const std::vector<std::string>& outputs, const WriteOptions& write) {
    for (const auto& out : outputs) checkOutput(out, write);
}

PixelType encodeOutputColour(Image& out, const std::string& path, const WriteOptions& wo,
                             const std::string& colourspaceOut, const std::string& ocioConfig,
                             bool integerInput, std::optional<ToneMap> tone) {
    const PixelType type = resolveOutputType(path, out, wo);
    const bool integer = type == PixelType::UInt8 || type == PixelType::UInt16;
    const ToneMap t = tone.value_or(ToneMap::None);
    if (t != ToneMap::None) {
        // Curves apply to colour, not to colour times coverage: unpremultiply first, and
        // integer files (PNG) then keep the straight alpha as written.
        const int a = out.alphaChannel();
        parallelFor(out.height, 0, [&](int j) {
            for (int i = 0; i < out.width; ++i) {
                float* p = out.at(i, j);
                const float al = a >= 0 ? p[a] : 1.0f;
                if (a >= 0 && al > 0 && al < 1)
                    for (int k = 0; k < 3; ++k) p[k] /= al;
                toneMapRgb(t, p);
                if (a >= 0 && !integer)
                    for (int k = 0; k < 3; ++k) p[k] *= al;
            }
        });
        if (a >= 0 && integer) out.metadata["oiio:UnassociatedAlpha"] = "1";
    }
    if (!colourspaceOut.empty()) {
        convertColourSpace(out, "scene_linear", colourspaceOut, ocioConfig);
        out.metadata["oiio:ColorSpace"] = colourspaceOut;
    } else if (integer) {
        linearToSrgb(out);
        out.metadata["oiio:ColorSpace"] = "sRGB";
    } else if (integerInput) {
        out.metadata["oiio:ColorSpace"] = "linear";
    }
    return type;
}

void checkImageBudget(int width, int height, int channels, size_t maxBytes,
                      const std::string& path) {
    const double bytes = double(width) * height * channels * sizeof(float);
    const size_t budget = maxBytes ? maxBytes : defaultMemoryBudget();
    if (bytes > double(budget))
        throw Error(ErrorKind::Usage,
                    path + ": a " + std::to_string(width) + "x" + std::to_string(height) +
                        " image needs " +
                        std::to_string(static_cast<long long>(bytes / (1 << 20))) +
                        " MiB, over the memory budget of " + std::to_string(budget >> 20) + " MiB",
                    Remedy::MemoryBudget);
}

PixelType writeOutput(Image& out, const FileOptions& o, PixelType sourceType, bool integerInput,
                      std::optional<ToneMap> toneMap, std::optional<LayoutKind> layout) {
    const std::vector<std::string> files =
        layout ? outputFiles(o.output, *layout) : std::vector<std::string>{o.output};
    WriteOptions wo = o.write;
    wo.sourceType = sourceType;
    if (o.progress) wo.progress = [&o](double f) { o.progress("writing", f); };
    const PixelType type = encodeOutputColour(out, files[0], wo, o.colourspaceOut, o.ocioConfig,
                                              integerInput, toneMap);
    if (files.size() == 6)
        writeCubeFaces(o.output, out, wo);
    else if (files.size() == 2)
        writeParaboloidHalves(o.output, out, wo);
    else
        writeImage(o.output, out, wo);
    return type;
}

bool isTextureOutput(const std::string& path) {
    return textureContainerOf(path).has_value();
}

LayoutSpec textureLayout(const LayoutSpec& spec, const std::string& path) {
    LayoutSpec t = spec;
    if (isFacePattern(path) || isHalfPattern(path))
        throw Error(ErrorKind::Usage, path +
                                          ": a texture file holds every face in one file; "
                                          "drop {face} / {half}");
    if (t.kind == LayoutKind::Cube) {
        if (t.convention != Convention::GL && t.convention != Convention::FFmpeg &&
            t.convention != Convention::ThreeJS)
            throw Error(ErrorKind::Usage,
                        path + ": a texture file's cube faces are OpenGL's (the gl preset); " +
                            conventionName(t.convention) + " faces would be read mirrored");
        t.arrangement = CubeArrangement::HStrip;
    }
    if (t.edgeSampled())
        throw Error(ErrorKind::Usage, path + ": a texture file cannot hold the edge-sampled " +
                                          conventionName(t.convention) + " layout");
    return t;
}

TexelFormat writeTextureOutput(std::vector<Image>& levels, const FileOptions& o, LayoutKind kind) {
    if (levels.empty()) throw Error(ErrorKind::Usage, o.output + ": no level to write");
    WriteOptions wo = o.write;
    wo.type = PixelType::Float;  // a texture holds linear floats: no sRGB, no tone map
    for (Image& img : levels)
        encodeOutputColour(img, o.output, wo, o.colourspaceOut, o.ocioConfig, false, std::nullopt);
    GpuTexture t;
    if (kind == LayoutKind::Cube) {
        t = cubeTextureFromStrips(levels);
    } else {
        for (Image& img : levels) t.levels.push_back({img});
    }
    // The strip is how envmap holds a cube in memory, not what the file holds: its faces.
    for (const auto& [k, v] : levels[0].metadata)
        if (k.rfind("envmap:", 0) == 0 && !(kind == LayoutKind::Cube && k == "envmap:arrangement"))
            t.metadata[k] = v;
    const TexelFormat f = resolveTexelFormat(o.texelFormat, t);
    writeTexture(o.output, t, f, wo);
    return f;
}

}  // namespace envmap
