// envmap generate: a procedural HDR sky with a sun, in any layout (generateFile).
#include <envmap/frontend/convert_args.h>
#include <envmap/tasks/generate.h>

#include <cstdio>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "../cli.h"

namespace envmap::cli {
namespace {

struct Args {
    GenerateOptions gen;
    std::string layout = "latlong", convention, arrangement, format = "auto";
    double sunElevation = 35, sunAzimuth = 140;
    CLI::Option *elevationGiven = nullptr, *azimuthGiven = nullptr;
    bool force = false;
    Printing print;
};

int run(Args& a) {
    GenerateOptions& g = a.gen;
    g.layout.kind = parseOption<LayoutKind>("--layout", a.layout, parseLayoutName, layoutNames());
    const PresetChoice preset = parsePreset(a.convention, a.arrangement);
    g.layout.convention = preset.convention;
    g.layout.arrangement = preset.arrangement;
    if (g.size <= 0) throw Error(ErrorKind::Usage, "--size must be positive");
    // Either angle alone moves the sun from SkyParams' default; the other keeps its help
    // default.
    if (a.elevationGiven->count() || a.azimuthGiven->count())
        g.sky.sunDirection = sunDirectionFrom(a.sunElevation, a.sunAzimuth);
    g.write.overwrite = a.force;
    g.write.type = parseOption<PixelType>("--format", a.format, parsePixelType, pixelTypeNames());
    attach(g.write, a.print.quiet);
    const auto flux = generateFile(g);
    const LayoutSpec made =
        LayoutSpec::withSize(g.layout.kind, g.size, g.layout.convention, g.layout.arrangement);
    if (a.print.json) {
        nlohmann::ordered_json j;
        j["output"] = g.output;
        j["layout"] = made.describe();
        j["width"] = made.width;
        j["height"] = made.height;
        j["flux"] = flux;
        std::cout << j.dump(2) << "\n";
    } else if (!a.print.quiet) {
        if (a.print.verbose) std::printf("%s: %s\n", g.output.c_str(), made.describe().c_str());
        std::printf("%s (flux %.4f %.4f %.4f)\n", g.output.c_str(), flux[0], flux[1], flux[2]);
    }
    return 0;
}

}  // namespace

void addGenerate(CLI::App& app, Commands& commands) {
    auto a = std::make_shared<Args>();
    auto* c =
        app.add_subcommand("generate", "render a procedural HDR sky with a sun into any layout");
    c->add_option("OUTPUT", a->gen.output, "output file")->required();
    c->add_option("--layout", a->layout, "layout: " + joinNames(layoutNames()));
    c->add_option("--size", a->gen.size, "size (lat-long height; face / disc / square side)")
        ->check(positive());
    c->add_option("--convention", a->convention, joinNames(conventionNames()) + " (default gl)");
    c->add_option("--arrangement", a->arrangement, "cube arrangement");
    a->elevationGiven = c->add_option("--sun-elevation", a->sunElevation,
                                      "sun elevation in degrees (35 if only --sun-azimuth)");
    a->azimuthGiven =
        c->add_option("--sun-azimuth", a->sunAzimuth,
                      "sun azimuth in degrees from +Z towards +X (140 if only --sun-elevation)");
    c->add_option("--sun-radiance", a->gen.sky.sunRadiance, "sun radiance");
    c->add_flag("--grid", a->gen.sky.orientationGrid,
                "draw a 15-degree grid and coloured axis markers");
    c->add_option("--supersample", a->gen.supersample, "samples per texel axis");
    c->add_flag("--force", a->force, "replace an existing output");
    addPrintingFlags(c, a->print, "also print the layout made");
    c->add_option("--format", a->format, "output pixel type: auto, half, float");
    c->add_option("--compression", a->gen.write.compression, "EXR compression");
    addExamples(c, {{"envmap generate sky.exr --size 512",
                     "a 1024x512 lat-long sky with a sun at 35 deg elevation"},
                    {"envmap generate grid.exr --layout cube --size 256 --grid",
                     "a cube with a 15-degree grid and axis markers, to check orientation"}});
    commands.push_back({c, [a] { return run(*a); }});
}

}  // namespace envmap::cli
