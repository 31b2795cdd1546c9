#include <envmap/core/detail/stopwatch.h>
#include <envmap/core/error.h>
#include <envmap/tasks/render_file.h>

#include <chrono>

namespace envmap {

using detail::secondsSince;

RenderReport renderFile(const RenderOptions& given) {
    RenderOptions o = given;
    o.write = guardingInputs(o.write, {o.input, o.mesh});
    RenderReport rep;
    o.camera.validate();
    if (o.settings.maxBounces < 1) throw Error(ErrorKind::Usage, "bounces must be at least 1");
    checkOutputPaths({o.output}, o.write);
    checkImageBudget(o.camera.width, o.camera.height, 4, o.maxBytes, o.output);
    // The scene first: a bad mesh fails before the environment is read.
    const Scene scene = makePreviewScene(o.object, o.mesh, o.mirrorPlane,
                                         o.maxBytes ? o.maxBytes : defaultMemoryBudget());

    auto t0 = std::chrono::steady_clock::now();
    const PreparedSource src = prepareSource(o);
    rep.source = src.detection;
    rep.nonFinite = src.nonFinite;
    auto layout = makeLayout(src.spec);
    rep.secondsRead = secondsSince(t0);

    auto t1 = std::chrono::steady_clock::now();
    const EnvironmentLookup env(src.image, *layout, o.filter, 16, o.settings.threads);
    Image out = renderScene(scene, o.camera, env, o.settings);
    rep.secondsRender = secondsSince(t1);

    out.metadata["Software"] = "envmap render";
    for (const char* k : {"Artist", "Copyright"})
        if (src.image.metadata.count(k)) out.metadata[k] = src.image.metadata.at(k);
    // A render is a new float image whatever the source was: Auto writes float EXRs.
    WriteOptions wo = o.write;
    wo.sourceType = PixelType::Float;
    const PixelType type = resolveOutputType(o.output, out, wo);
    const bool integer = type == PixelType::UInt8 || type == PixelType::UInt16;
    rep.toneMap = o.toneMap.value_or(integer ? ToneMap::Filmic : ToneMap::None);
    auto t2 = std::chrono::steady_clock::now();
    rep.outputType =
        writeOutput(out, o, PixelType::Float, src.integerFile(), rep.toneMap, std::nullopt);
    rep.secondsWrite = secondsSince(t2);
    return rep;
}

}  // namespace envmap
