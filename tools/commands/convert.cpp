// envmap to-cube, to-latlong, to-angular, to-mirrorball, to-paraboloid, to-octahedral:
// one conversion each (convertFile).
#include <envmap/frontend/convert_args.h>
#include <envmap/tasks/convert.h>

#include <cstdio>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "../cli.h"

namespace envmap::cli {
namespace {

struct Args : ConvertArgs {
    Printing print;
};

int run(LayoutKind to, const Args& a) {
    ConvertOptions o = toConvertOptions(to, a);
    attach(o.write, a.print.quiet);
    Progress progress(!a.print.quiet && !a.print.json);
    o.progress = progress.steps();

    const ConvertReport r = convertFile(o);
    if (a.print.json) {
        nlohmann::ordered_json j = sourceJson(a.input, r.source);
        j["to"] = r.target.describe();
        j["outputs"] = r.outputs;
        j["output_type"] =
            r.mipLevels ? texelFormatName(r.texelFormat) : pixelTypeName(r.outputType);
        if (r.mipLevels) j["mip_levels"] = r.mipLevels;
        j["flux_in"] = r.fluxIn;
        j["flux_out"] = r.fluxOut;
        j["relative_flux_difference"] = r.relativeFluxDifference;
        j["non_finite_texels"] = r.nonFinite;
        j["seconds"] = {
            {"read", r.secondsRead}, {"resample", r.secondsResample}, {"write", r.secondsWrite}};
        std::cout << j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) << "\n";
        return 0;
    }
    if (a.print.quiet) return 0;
    if (r.nonFinite > 0)
        std::cerr << "envmap: warning: " << a.input << ": " << r.nonFinite
                  << " texels with NaN/Inf ("
                  << (a.nan == "keep" ? "kept; --nan zero or --nan neighbors replaces them"
                                      : "replaced")
                  << ")\n";
    if (a.print.verbose) {
        std::printf("%s: %s [%s]\n", a.input.c_str(), r.source.spec.describe().c_str(),
                    r.source.reason.c_str());
        if (r.mipLevels)
            std::printf("  -> %s, %s, %d mip levels\n", r.target.describe().c_str(),
                        texelFormatName(r.texelFormat), r.mipLevels);
        else
            std::printf("  -> %s, %s\n", r.target.describe().c_str(), pixelTypeName(r.outputType));
        std::printf("  flux difference %.3e (relative, worst channel)\n", r.relativeFluxDifference);
        std::printf("  read %.3f s, resample %.3f s, write %.3f s\n", r.secondsRead,
                    r.secondsResample, r.secondsWrite);
    }
    for (const auto& out : r.outputs) std::printf("%s\n", out.c_str());
    return 0;
}

std::vector<Example> examplesOf(LayoutKind kind) {
    switch (kind) {
        case LayoutKind::Cube:
            return {{"envmap to-cube sky.hdr sky_cube.exr",
                     "an hcross keeping the source's angular resolution"},
                    {"envmap to-cube sky.hdr 'faces/sky_{face}.exr' --size 1024",
                     "six 1024-px face files, px nx py ny pz nz"},
                    {"envmap to-cube sky.hdr sky.ktx2 --size 512",
                     "an OpenGL cube texture with its mip chain"}};
        case LayoutKind::LatLong:
            return {{"envmap to-latlong probe.hdr sky.exr --from angular --width 2048",
                     "a light probe unwrapped into a 2048x1024 lat-long"},
                    {"envmap to-latlong cross.hdr sky.hdr --convention threejs",
                     "a lat-long as three.js' EquirectangularReflectionMapping shows it"}};
        case LayoutKind::Angular:
            return {{"envmap to-angular sky.hdr probe.exr --size 1000",
                     "Debevec's angular map, 1000 px across"}};
        case LayoutKind::MirrorBall:
            return {{"envmap to-mirrorball sky.hdr ball.exr --size 512",
                     "an OpenGL sphere map (the viewer at +Z)"}};
        case LayoutKind::Paraboloid:
            return {{"envmap to-paraboloid sky.hdr 'dp_{half}.exr' --size 512",
                     "front and back paraboloids as two files"}};
        default:
            return {{"envmap to-octahedral sky.hdr oct.exr --size 1024 --equal-area",
                     "Clarberg's equal-area octahedral map (pbrt-v4's layout)"}};
    }
}

void add(CLI::App& app, Commands& commands, const char* name, LayoutKind kind, const char* help) {
    auto a = std::make_shared<Args>();
    auto* c = app.add_subcommand(name, help);
    const bool cube = kind == LayoutKind::Cube, latlong = kind == LayoutKind::LatLong;
    addFileOptions(
        c, *a,
        {"input map (or a pattern with {face} for six cube faces, {half} for paraboloid halves)",
         "output file (the format follows the extension; {face} / {half} patterns allowed)",
         "tone curve before encoding: none (default; 8/16-bit outputs clip at 1), clamp, "
         "reinhard, filmic; float outputs take it too"});
    c->add_option("--size", a->size,
                  latlong ? "output height (width = 2 x size)"
                          : "output face / disc / square / hemisphere side (default: keep the "
                            "source's angular resolution)")
        ->check(positive());
    if (latlong)
        c->add_option("--width", a->width, "output width (height = width / 2)")->check(positive());
    if (cube)
        c->add_option("--arrangement", a->arrangement,
                      "hcross, vcross, hstrip, vstrip, 3x2, exr (OpenEXR N x 6N), or faces (use "
                      "{face} in OUTPUT)");
    if (kind == LayoutKind::Octahedral)
        c->add_flag("--equal-area", a->equalArea,
                    "equal-area octahedral (Clarberg; pbrt-v4's layout)");
    c->add_option(
        "--convention", a->convention,
        "output convention (tool preset): " + joinNames(conventionNames()) + " (default gl)");
    addPrintingFlags(c, a->print, "print the layouts, flux difference and timings");
    addExamples(c, examplesOf(kind));
    commands.push_back({c, [kind, a] { return run(kind, *a); }});
}

}  // namespace

void addConvert(CLI::App& app, Commands& commands) {
    add(app, commands, "to-cube", LayoutKind::Cube,
        "convert to a cube map (cross, strip, 3x2, OpenEXR cube or six files)");
    add(app, commands, "to-latlong", LayoutKind::LatLong,
        "convert to a lat-long (equirectangular) map");
    add(app, commands, "to-angular", LayoutKind::Angular,
        "convert to an angular light probe (Debevec)");
    add(app, commands, "to-mirrorball", LayoutKind::MirrorBall,
        "convert to a mirror ball (OpenGL sphere map)");
    add(app, commands, "to-paraboloid", LayoutKind::Paraboloid,
        "convert to a dual paraboloid (front | back, or {half} files)");
    add(app, commands, "to-octahedral", LayoutKind::Octahedral,
        "convert to an octahedral map (--equal-area for Clarberg's)");
}

}  // namespace envmap::cli
