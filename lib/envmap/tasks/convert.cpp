#include <envmap/core/detail/stopwatch.h>
#include <envmap/core/error.h>
#include <envmap/core/pyramid.h>
#include <envmap/io/face_patterns.h>
#include <envmap/tasks/convert.h>

#include <chrono>
#include <cmath>

namespace envmap {

int matchingSize(const Layout& from, LayoutKind to) {
    const int ref = 1024;
    auto probe = makeLayout(LayoutSpec::withSize(to, ref));
    const double k = centreTexelAngle(*probe) * ref;  // angle ~ k / size
    return std::max(1, static_cast<int>(std::lround(k / centreTexelAngle(from))));
}

ConvertReport convertFile(const ConvertOptions& given) {
    ConvertOptions o = given;
    o.write = guardingInputs(o.write, {o.input});
    ConvertReport rep;
    auto t0 = std::chrono::steady_clock::now();
    if (o.size < 0) throw Error(ErrorKind::Usage, "the output size must be positive");

    const auto outputs = outputFiles(o.output, o.to);
    checkOutputPaths(outputs, o.write);

    PreparedSource src = prepareSource(o);
    rep.secondsRead = detail::secondsSince(t0);
    rep.source = src.detection;
    rep.inputInfo = src.info;
    rep.nonFinite = src.nonFinite;
    auto from = makeLayout(src.spec);

    LayoutSpec ts;
    ts.kind = o.to;
    ts.arrangement =
        o.toArrangement.value_or(defaultArrangement(o.toConvention.value_or(Convention::GL)));
    if (o.to == LayoutKind::Cube && isFacePattern(o.output))
        ts.arrangement = CubeArrangement::HStrip;
    ts.convention = o.toConvention.value_or(
        o.to == LayoutKind::Cube ? defaultConvention(ts.arrangement) : Convention::GL);
    const bool texture = isTextureOutput(o.output);
    if (texture) ts = textureLayout(ts, o.output);
    const int size = o.size > 0 ? o.size : matchingSize(*from, o.to);
    {
        LayoutSpec sized = LayoutSpec::withSize(ts.kind, size, ts.convention, ts.arrangement);
        ts.width = sized.width;
        ts.height = sized.height;
    }
    checkImageBudget(ts.width, ts.height, src.image.channels, o.maxBytes, o.output);
    auto to = makeLayout(ts);
    rep.target = ts;

    auto t1 = std::chrono::steady_clock::now();
    if (o.progress && !o.resample.progress)
        o.resample.progress = [&o](double f) { o.progress("resampling", f); };
    ResampleResult r = resample(src.image, *from, *to, o.resample);
    rep.secondsResample = detail::secondsSince(t1);
    src.image = Image();  // release the input before encoding and writing
    rep.fluxIn = r.fluxIn;
    rep.fluxOut = r.fluxOut;
    rep.relativeFluxDifference = r.relativeFluxDifference;

    Image& out = r.image;
    tagLayout(out, ts);
    for (const auto& [k, v] : o.metadata) out.metadata[k] = v;
    auto t2 = std::chrono::steady_clock::now();
    if (texture) {
        // Engines sample a texture with trilinear filtering: give them the full chain.
        std::vector<Image> levels = mipChain(out, *to);
        rep.mipLevels = static_cast<int>(levels.size());
        rep.texelFormat = writeTextureOutput(levels, o, o.to);
    } else {
        rep.outputType = writeOutput(out, o, src.info.type, src.integerFile(), o.toneMap, o.to);
    }
    rep.secondsWrite = detail::secondsSince(t2);
    rep.outputs = outputs;
    return rep;
}

}  // namespace envmap
