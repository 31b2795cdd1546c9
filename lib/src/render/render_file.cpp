#include <envmap/colour.h>
#include <envmap/detect.h>
#include <envmap/error.h>
#include <envmap/render.h>

#include <chrono>

#include "../stopwatch.h"

namespace envmap {

using detail::secondsSince;

RenderReport renderFile(const RenderOptions& o) {
    RenderReport rep;
    o.camera.validate();
    if (o.settings.maxBounces < 1) throw Error(ErrorKind::Usage, "--bounces must be at least 1");
    checkOutputPaths({o.output}, o.input, o.write.overwrite);
    const double outBytes = double(o.camera.width) * o.camera.height * 4 * sizeof(float);
    if (outBytes > double(o.maxBytes ? o.maxBytes : defaultMemoryBudget()))
        throw Error(ErrorKind::Usage, "a " + std::to_string(o.camera.width) + "x" +
                                          std::to_string(o.camera.height) +
                                          " image is over the memory budget (--max-memory)");
    // The scene first: a bad mesh fails before the environment is read.
    const Scene scene = makePreviewScene(o.object, o.mesh, o.mirrorPlane);

    auto t0 = std::chrono::steady_clock::now();
    FileInfo info;
    Image src = readLinearEnvironment(o.input, o.from, o.maxBytes, o.colourspaceIn, o.ocioConfig,
                                      &rep.source, &info);
    rep.nonFinite = handleNonFinite(src, o.nan);
    applyExposure(src, o.exposure);
    LayoutSpec spec = rep.source.spec;
    spec.orientation = o.rotate;
    auto layout = makeLayout(spec);
    rep.secondsRead = secondsSince(t0);

    auto t1 = std::chrono::steady_clock::now();
    const EnvironmentLookup env(src, *layout, o.filter, 16, o.settings.threads);
    Image out = renderScene(scene, o.camera, env, o.settings);
    rep.secondsRender = secondsSince(t1);

    out.metadata["Software"] = "envmap render";
    for (const char* k : {"Artist", "Copyright"})
        if (src.metadata.count(k)) out.metadata[k] = src.metadata.at(k);
    WriteOptions wo = o.write;
    wo.sourceType = PixelType::Float;
    const PixelType type = resolveOutputType(o.output, out, wo);
    const bool integer = type == PixelType::UInt8 || type == PixelType::UInt16;
    rep.toneMap = o.toneMap.value_or(integer ? ToneMap::Filmic : ToneMap::None);
    const bool integerInput = info.type == PixelType::UInt8 || info.type == PixelType::UInt16;
    rep.outputType = encodeOutputColour(out, o.output, wo, o.colourspaceOut, o.ocioConfig,
                                        integerInput, rep.toneMap);
    auto t2 = std::chrono::steady_clock::now();
    writeImage(o.output, out, wo);
    rep.secondsWrite = secondsSince(t2);
    return rep;
}

}  // namespace envmap
