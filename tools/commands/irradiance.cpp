// envmap irradiance: spherical-harmonic coefficients of the radiance, the irradiance they
// give, and an irradiance map (irradianceFile).
#include <envmap/frontend/convert_args.h>
#include <envmap/tasks/irradiance.h>

#include <cstdio>
#include <iostream>
#include <memory>

#include "../cli.h"

namespace envmap::cli {
namespace {

struct Args : FileArgs {
    int order = 3, size = 32;
    std::string json, layout = "cube", convention, arrangement;
    bool quiet = false;
};

int run(const Args& a) {
    IrradianceOptions o;
    toFileOptions(a, &o);
    attach(o.write);
    o.order = a.order;
    if (a.order < 1 || a.order > kMaxShOrder)
        throw Error(ErrorKind::Usage, "--order must be 1 to " + std::to_string(kMaxShOrder));
    o.json = a.json;
    o.threads = a.threads;
    o.mapLayout.kind =
        parseOption<LayoutKind>("--layout", a.layout, parseLayoutName, layoutNames());
    const PresetChoice preset = parsePreset(a.convention, a.arrangement);
    o.mapLayout.convention = preset.convention;
    o.mapLayout.arrangement = preset.arrangement;
    if (a.size < 1) throw Error(ErrorKind::Usage, "--size must be positive");
    o.mapSize = a.size;
    const IrradianceReport r = irradianceFile(o);
    if (a.quiet) return 0;
    if (r.nonFinite > 0)
        std::cerr << "envmap: warning: " << a.input << ": " << r.nonFinite
                  << " texels with NaN/Inf (counted as 0)\n";
    std::cout << toText(r);
    for (const auto& f : r.outputs) std::printf("%s\n", f.c_str());
    return 0;
}

}  // namespace

void addIrradiance(CLI::App& app, Commands& commands) {
    auto a = std::make_shared<Args>();
    a->nan = "zero";
    auto* c = app.add_subcommand(
        "irradiance",
        "spherical-harmonic coefficients of the radiance and the irradiance they give; "
        "optionally an irradiance map");
    FileOptionsHelp help{"environment map, any layout",
                         "irradiance map (E/pi per texel), any layout (--layout)",
                         "8/16-bit maps: none (default), clamp, reinhard, filmic", "zero"};
    help.outputRequired = false;
    addFileOptions(c, *a, help);
    c->add_option("--order", a->order,
                  "bands of spherical harmonics: 2 (4 coefficients), 3 (9, the default), 4 (16)");
    c->add_option("--json", a->json,
                  "write the coefficients, their basis, normalisation and frame as JSON");
    c->add_option("--layout", a->layout,
                  "layout of the --output map: " + joinNames(layoutNames()) + " (default cube)");
    c->add_option("--size", a->size, "size of the --output map (default 32)");
    c->add_option("--convention", a->convention, "convention of the --output map");
    c->add_option("--arrangement", a->arrangement, "cube arrangement of the --output map");
    c->add_flag("-q,--quiet", a->quiet, "print nothing but errors");
    commands.push_back({c, [a] { return run(*a); }});
}

}  // namespace envmap::cli
