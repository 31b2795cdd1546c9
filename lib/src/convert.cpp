#include <envmap/colour.h>
#include <envmap/convert.h>
#include <envmap/error.h>
#include <envmap/name_table.h>
#include <envmap/parallel.h>

#include <chrono>
#include <cmath>
#include <filesystem>

#include "stopwatch.h"

namespace fs = std::filesystem;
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

namespace {

// Angular size of a texel at the layout's centre direction (+Z in its frame).
double centreTexelAngle(const Layout& L) {
    const Vec2 p = L.position({0, 0, 1});
    return std::sqrt(L.areaElement(p));
}

bool sameFile(const std::string& a, const std::string& b) {
    std::error_code ec;
    return fs::exists(a, ec) && fs::exists(b, ec) && fs::equivalent(a, b, ec);
}

std::vector<std::string> expandOutputs(const std::string& out, LayoutKind kind) {
    if (kind == LayoutKind::Cube && isFacePattern(out)) {
        std::vector<std::string> v;
        for (int f = 0; f < 6; ++f) v.push_back(expandPattern(out, "face", faceFileName(f)));
        return v;
    }
    if (kind == LayoutKind::Paraboloid && isHalfPattern(out))
        return {expandPattern(out, "half", "front"), expandPattern(out, "half", "back")};
    return {out};
}

}  // namespace

void checkOutputPaths(const std::vector<std::string>& outputs, const std::string& input,
                      bool overwrite) {
    for (const auto& out : outputs) {
        if (sameFile(out, input) || out == input)
            throw Error(ErrorKind::Usage,
                        out + ": is the input; envmap never overwrites its input");
        if (!overwrite && fs::exists(out))
            throw Error(ErrorKind::Output, out + ": exists (use --force to replace it)");
    }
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

int matchingSize(const Layout& from, LayoutKind to) {
    const int ref = 1024;
    auto probe = makeLayout(LayoutSpec::withSize(to, ref));
    const double k = centreTexelAngle(*probe) * ref;  // angle ~ k / size
    return std::max(1, static_cast<int>(std::lround(k / centreTexelAngle(from))));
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

Image readEnvironment(const std::string& path, const LayoutHints& hints, size_t maxBytes,
                      Detection* det, FileInfo* info) {
    ReadOptions ro;
    ro.maxBytes = maxBytes;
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
                            Detection* det, FileInfo* info) {
    Image img = readEnvironment(path, hints, maxBytes, det, info);
    // The working space is the config's scene_linear role.
    if (!colourspaceIn.empty())
        convertColourSpace(img, colourspaceIn, "scene_linear", ocioConfig);
    else if (info->type == PixelType::UInt8 || info->type == PixelType::UInt16)
        srgbToLinear(img);
    return img;
}

ConvertReport convertFile(const ConvertOptions& o) {
    ConvertReport rep;
    auto t0 = std::chrono::steady_clock::now();
    if (o.size < 0) throw Error(ErrorKind::Usage, "--size must be positive");

    const auto outputs = expandOutputs(o.output, o.to);
    checkOutputPaths(outputs, o.input, o.write.overwrite);

    // Colour: to scene-linear before any filtering.
    Image src = readLinearEnvironment(o.input, o.from, o.maxBytes, o.colourspaceIn, o.ocioConfig,
                                      &rep.source, &rep.inputInfo);
    rep.secondsRead = detail::secondsSince(t0);
    const bool integerInput =
        rep.inputInfo.type == PixelType::UInt8 || rep.inputInfo.type == PixelType::UInt16;
    rep.nonFinite = handleNonFinite(src, o.nan);
    applyExposure(src, o.exposure);

    LayoutSpec fromSpec = rep.source.spec;
    fromSpec.orientation = o.rotate;
    auto from = makeLayout(fromSpec);

    LayoutSpec ts;
    ts.kind = o.to;
    ts.arrangement = o.toArrangement.value_or(
        o.toConvention == Convention::OpenEXR ? CubeArrangement::OpenEXR : CubeArrangement::HCross);
    if (o.to == LayoutKind::Cube && isFacePattern(o.output))
        ts.arrangement = CubeArrangement::HStrip;
    ts.convention = o.toConvention.value_or(
        o.to == LayoutKind::Cube ? defaultConvention(ts.arrangement) : Convention::GL);
    const int size = o.size > 0 ? o.size : matchingSize(*from, o.to);
    {
        LayoutSpec sized = LayoutSpec::withSize(ts.kind, size, ts.convention, ts.arrangement);
        ts.width = sized.width;
        ts.height = sized.height;
    }
    const double outBytes = double(ts.width) * ts.height * src.channels * sizeof(float);
    const size_t budget = o.maxBytes ? o.maxBytes : defaultMemoryBudget();
    if (outBytes > double(budget))
        throw Error(ErrorKind::Usage,
                    "output " + std::to_string(ts.width) + "x" + std::to_string(ts.height) +
                        " needs " + std::to_string(static_cast<long long>(outBytes / (1 << 20))) +
                        " MiB, over the memory budget (--max-memory)");
    auto to = makeLayout(ts);
    rep.target = ts;

    auto t1 = std::chrono::steady_clock::now();
    ResampleResult r = resample(src, *from, *to, o.resample);
    rep.secondsResample = detail::secondsSince(t1);
    src = Image();  // release the input before encoding and writing
    rep.fluxIn = r.fluxIn;
    rep.fluxOut = r.fluxOut;
    rep.relativeFluxDifference = r.relativeFluxDifference;

    Image& out = r.image;
    tagLayout(out, ts);
    for (const auto& [k, v] : o.metadata) out.metadata[k] = v;
    WriteOptions wo = o.write;
    wo.sourceType = rep.inputInfo.type;
    rep.outputType = encodeOutputColour(out, outputs[0], wo, o.colourspaceOut, o.ocioConfig,
                                        integerInput, o.toneMap);

    auto t2 = std::chrono::steady_clock::now();
    if (o.to == LayoutKind::Cube && isFacePattern(o.output))
        writeCubeFaces(o.output, out, wo);
    else if (o.to == LayoutKind::Paraboloid && isHalfPattern(o.output))
        writeParaboloidHalves(o.output, out, wo);
    else
        writeImage(o.output, out, wo);
    rep.secondsWrite = detail::secondsSince(t2);
    rep.outputs = outputs;
    return rep;
}

}  // namespace envmap
