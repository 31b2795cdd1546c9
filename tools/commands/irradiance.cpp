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
    std::string sh, layout = "cube", convention, arrangement, map = "exact";
    Printing print;
};

int run(const Args& a) {
    IrradianceOptions o;
    toFileOptions(a, &o);
    attach(o.write, a.print.quiet);
    Progress progress(!a.print.quiet && !a.print.json);
    o.progress = progress.steps();
    o.order = a.order;
    o.json = a.sh;
    o.threads = a.threads;
    o.mapLayout.kind =
        parseOption<LayoutKind>("--layout", a.layout, parseLayoutName, layoutNames());
    const PresetChoice preset = parsePreset(a.convention, a.arrangement);
    o.mapLayout.convention = preset.convention;
    o.mapLayout.arrangement = preset.arrangement;
    o.mapSize = a.size;
    if (a.map != "exact" && a.map != "sh")
        throw Error(ErrorKind::Usage, "--map: unknown value '" + a.map + "' (one of: exact, sh)");
    o.mapFromSH = a.map == "sh";
    const IrradianceReport r = irradianceFile(o);
    if (a.print.json) {
        std::cout << toJson(r, a.input) << "\n";
        return 0;
    }
    if (a.print.quiet) return 0;
    if (r.nonFinite > 0)
        std::cerr << "envmap: warning: " << a.input << ": " << r.nonFinite
                  << " texels with NaN/Inf (counted as 0)\n";
    if (a.print.verbose)
        std::printf("%s: %s [%s]\n", a.input.c_str(), r.sourceSpec.describe().c_str(),
                    r.source.reason.c_str());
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
                  "bands of spherical harmonics, 1-5: 1 (the mean), 2 (4 coefficients), 3 (9, "
                  "the default), 4 (16; band 3 adds nothing to irradiance), 5 (25: band 4, as "
                  "cmft)")
        ->check(CLI::Range(1, kMaxShOrder));
    c->add_option("--sh", a->sh,
                  "write the coefficients, their basis, normalisation and frame to this JSON "
                  "file (what --json prints)");
    c->add_option("--layout", a->layout,
                  "layout of the --output map: " + joinNames(layoutNames()) + " (default cube)");
    c->add_option("--size", a->size, "size of the --output map (default 32)")->check(positive());
    c->add_option("--map", a->map,
                  "what the --output map holds: exact (default: the cosine convolution itself) "
                  "or sh (the --order series, as a shader taking the coefficients computes it)");
    c->add_option("--convention", a->convention, "convention of the --output map");
    c->add_option("--arrangement", a->arrangement, "cube arrangement of the --output map");
    addPrintingFlags(c, a->print, "also print the source's layout and how it was detected");
    addExamples(c,
                {{"envmap irradiance sky.exr", "print the 9 irradiance coefficients per channel"},
                 {"envmap irradiance sky.exr --sh sky_sh.json -o sky_irr.exr --size 32",
                  "write them as JSON, and a 32-px irradiance cube (hcross)"},
                 {"envmap irradiance sky.hdr --order 4 --json",
                  "16 coefficients and their basis as JSON on stdout"}});
    commands.push_back({c, [a] { return run(*a); }});
}

}  // namespace envmap::cli
