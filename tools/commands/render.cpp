// envmap render and envmap to-perspective: a preview of the map (renderFile).
#include <envmap/frontend/render_args.h>
#include <envmap/tasks/render_file.h>

#include <cstdio>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "../cli.h"

namespace envmap::cli {
namespace {

struct Args : RenderArgs {
    Printing print;
};

int run(const Args& a, bool perspective) {
    RenderOptions o = perspective ? toPerspectiveOptions(a) : toRenderOptions(a);
    attach(o.write, a.print.quiet);
    Progress progress(!a.print.quiet && !a.print.json, "rendering");
    o.settings.progress = [&progress](double f) { progress(f); };
    o.progress = progress.steps();
    const RenderReport r = renderFile(o);
    if (a.print.json) {
        nlohmann::ordered_json j = sourceJson(a.input, r.source);
        j["output"] = a.output;
        j["output_type"] = pixelTypeName(r.outputType);
        j["tonemap"] = toneMapName(r.toneMap);
        j["non_finite_texels"] = r.nonFinite;
        j["size"] = {o.camera.width, o.camera.height};
        j["seconds"] = {
            {"read", r.secondsRead}, {"render", r.secondsRender}, {"write", r.secondsWrite}};
        std::cout << j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) << "\n";
        return 0;
    }
    if (a.print.quiet) return 0;
    if (r.nonFinite > 0)
        std::cerr << "envmap: warning: " << a.input << ": " << r.nonFinite
                  << " texels with NaN/Inf (" << (a.nan == "keep" ? "kept" : "replaced") << ")\n";
    if (a.print.verbose) {
        std::printf("%s: %s [%s]\n", a.input.c_str(), r.source.spec.describe().c_str(),
                    r.source.reason.c_str());
        std::printf("  -> %dx%d %s, tone map %s\n", o.camera.width, o.camera.height,
                    pixelTypeName(r.outputType), toneMapName(r.toneMap));
        std::printf("  read %.3f s, render %.3f s, write %.3f s\n", r.secondsRead, r.secondsRender,
                    r.secondsWrite);
    }
    std::printf("%s\n", a.output.c_str());
    return 0;
}

void add(CLI::App& app, Commands& commands, bool perspective) {
    auto a = std::make_shared<Args>();
    CLI::App* c;
    if (perspective) {
        a->fov = 90;
        c = app.add_subcommand("to-perspective",
                               "extract a rectilinear (pinhole camera) view in any direction");
    } else {
        c = app.add_subcommand(
            "render", "render a perfectly reflective sphere, torus, cube or mesh lit by the map");
    }
    addFileOptions(
        c, *a,
        {"environment map, any layout", "image: .png/.jpg (tone-mapped, sRGB) or .exr/.hdr/.tif",
         perspective ? "tone curve before encoding: none (default), clamp, reinhard, filmic; "
                       "float outputs take it too"
                     : "tone curve: filmic (default for 8/16-bit outputs), reinhard, clamp, "
                       "none; float outputs stay linear unless given",
         "zero"});
    if (perspective) {
        c->add_option("--yaw", a->yaw,
                      "view direction: degrees about +Y (0 looks along -Z, 90 "
                      "toward -X, 180 at the lat-long centre +Z)");
        c->add_option("--pitch", a->pitch, "degrees up from the horizon");
        c->add_option("--roll", a->roll, "degrees about the view direction");
        c->add_option("--fov", a->fov, "horizontal field of view in degrees (default 90)");
    } else {
        c->add_option("--object", a->object, "sphere (default), torus, cube, none");
        c->add_option("--mesh", a->mesh, "a triangle mesh (OBJ), fitted into the unit sphere");
        c->add_option("--mirror-plane", a->mirrorPlane,
                      "a planar mirror a,b,c,d: the plane a x + b y + c z + d = 0");
        c->add_flag("--mirror-floor", a->mirrorFloor, "a mirror floor under the object (y = -1)");
        c->add_option("--eye", a->eye, "camera position x,y,z (default 0,1,4)");
        c->add_option("--target", a->target, "point looked at (default 0,0,0)");
        c->add_option("--up", a->up, "camera up vector (default 0,1,0)");
        c->add_option("--fov", a->fov, "horizontal field of view in degrees (default 40)");
        c->add_option("--samples", a->samples,
                      "rays per pixel along each axis (default 3: 9 rays)");
        c->add_option("--bounces", a->bounces, "most mirror bounces per ray (default 8)");
        c->add_flag("--no-bg", a->noBackground,
                    "no environment behind the object: alpha 0 there (RGBA output)");
    }
    c->add_option("--size", a->size, "image size: N or WxH (default 512)");
    addPrintingFlags(c, a->print, "print the input layout and timings");
    if (perspective)
        addExamples(c, {{"envmap to-perspective sky.hdr view.png --yaw 90 --pitch 10",
                         "a 512x512 view toward -X, 10 deg up, 90 deg wide"},
                        {"envmap to-perspective sky.exr view.exr --size 1920x1080 --fov 70",
                         "a linear float HD view along -Z"}});
    else
        addExamples(c, {{"envmap render sky.hdr ball.png", "a mirror sphere lit by the map"},
                        {"envmap render sky.hdr bunny.png --mesh bunny.obj --mirror-floor",
                         "a mirror mesh over a mirror floor"}});
    commands.push_back({c, [a, perspective] { return run(*a, perspective); }});
}

}  // namespace

void addRender(CLI::App& app, Commands& commands) {
    add(app, commands, false);
    add(app, commands, true);
}

}  // namespace envmap::cli
