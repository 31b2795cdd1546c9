// envmap prefilter: a GGX-prefiltered mip chain, one file per level (prefilterFile);
// envmap brdf-lut: the split-sum BRDF table (writeBrdfLut).
#include <envmap/frontend/convert_args.h>
#include <envmap/tasks/prefilter_file.h>

#include <cstdio>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "../cli.h"

namespace envmap::cli {
namespace {

struct Args : FileArgs {
    int size = 256, levels = 0, samples = 128, shOrder = 3;
    std::string layout = "cube", convention, arrangement, roughnessMap = "linear", sh;
    Printing print;
};

int run(const Args& a) {
    PrefilterFileOptions o;
    toFileOptions(a, &o);
    attach(o.write, a.print.quiet);
    o.layout.kind = parseOption<LayoutKind>("--layout", a.layout, parseLayoutName, layoutNames());
    const PresetChoice preset = parsePreset(a.convention, a.arrangement);
    o.layout.convention = preset.convention;
    o.layout.arrangement = preset.arrangement;
    if (a.levels < 0) throw Error(ErrorKind::Usage, "--levels must be positive (0: all)");
    if (a.roughnessMap != "linear")
        throw Error(ErrorKind::Usage,
                    "--roughness-map: unknown value '" + a.roughnessMap + "' (one of: linear)");
    o.size = a.size;
    o.prefilter.levels = a.levels;
    o.prefilter.samples = a.samples;
    o.prefilter.threads = a.threads;
    o.shJson = a.sh;
    o.shOrder = a.shOrder;
    Progress progress(!a.print.quiet && !a.print.json);
    o.progress = progress.steps();
    const PrefilterReport r = prefilterFile(o);
    if (a.print.json) {
        nlohmann::ordered_json j = sourceJson(a.input, r.source);
        j["outputs"] = r.outputs;
        for (size_t k = 0; k < r.levels.size(); ++k)
            j["levels"].push_back({{"layout", r.levels[k].describe()},
                                   {"width", r.levels[k].width},
                                   {"height", r.levels[k].height},
                                   {"roughness", r.roughness[k]}});
        if (r.texelFormat != TexelFormat::Auto) j["texel_format"] = texelFormatName(r.texelFormat);
        j["seconds"] = {{"read", r.secondsRead},
                        {"prefilter", r.secondsPrefilter},
                        {"sh", r.secondsSH},
                        {"write", r.secondsWrite}};
        std::cout << j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) << "\n";
        return 0;
    }
    if (a.print.quiet) return 0;
    if (a.print.verbose) {
        std::printf("%s: %s [%s]\n", a.input.c_str(), r.source.spec.describe().c_str(),
                    r.source.reason.c_str());
        for (size_t k = 0; k < r.levels.size(); ++k)
            std::printf("  level %zu: %s, roughness %.4g\n", k, r.levels[k].describe().c_str(),
                        r.roughness[k]);
        std::printf("  read %.3f s, prefilter %.3f s, SH %.3f s, write %.3f s\n", r.secondsRead,
                    r.secondsPrefilter, r.secondsSH, r.secondsWrite);
    }
    for (const auto& f : r.outputs) std::printf("%s\n", f.c_str());
    return 0;
}

}  // namespace

void addPrefilter(CLI::App& app, Commands& commands) {
    auto a = std::make_shared<Args>();
    auto* c = app.add_subcommand(
        "prefilter",
        "GGX-prefiltered radiance for image-based lighting: level k convolved for roughness "
        "k / (levels - 1), one file per level");
    addFileOptions(
        c, *a,
        {"environment map, any layout",
         "output name with {level} (0 = sharpest), e.g. sky_{level}.exr, or one .ktx2 / .dds "
         "texture holding the chain as its mip levels",
         "8/16-bit outputs: none (default), clamp, reinhard, filmic"});
    c->add_option("--size", a->size, "level 0's size (cube face side; default 256)")
        ->check(positive());
    c->add_option("--levels", a->levels, "levels (default: down to 1 texel)")->check(positive());
    c->add_option("--samples", a->samples,
                  "importance samples per texel of level 2 (default 128); each level above takes "
                  "4x the one below, at most 65536")
        ->check(positive());
    c->add_option("--sh", a->sh,
                  "also write level 0's spherical-harmonic coefficients and irradiance (JSON, "
                  "as envmap irradiance --json)");
    c->add_option("--sh-order", a->shOrder,
                  "bands of spherical harmonics for --sh, 1-5 (default 3: 9 coefficients), as "
                  "irradiance --order")
        ->check(CLI::Range(1, kMaxShOrder));
    c->add_option("--roughness-map", a->roughnessMap,
                  "roughness of level k: linear (k / (levels - 1), the default)");
    c->add_option("--layout", a->layout, "layout of the levels (default cube)");
    c->add_option("--convention", a->convention, "output convention (default gl)");
    c->add_option("--arrangement", a->arrangement, "cube arrangement (default hcross)");
    addPrintingFlags(c, a->print, "print the levels, their roughness and timings");
    addExamples(c, {{"envmap prefilter sky.hdr sky_ggx.ktx2 --size 256",
                     "a 256-px cube chain, roughness 0 to 1 over its 9 mip levels, in one KTX2"},
                    {"envmap prefilter sky.hdr 'ggx/sky_{level}.exr' --levels 6 --sh sky_sh.json",
                     "six hcross EXR files, and level 0's SH coefficients"}});
    commands.push_back({c, [a] { return run(*a); }});

    struct LutArgs {
        std::string output, visibility = "separable";
        int size = 128;
        bool force = false;
        Printing print;
    };
    auto l = std::make_shared<LutArgs>();
    auto* lc = app.add_subcommand(
        "brdf-lut",
        "the split-sum BRDF table: scale (R) and bias (G) of F0 and their sum (B), per n.v and "
        "roughness");
    lc->add_option("OUTPUT", l->output, "output image (float EXR recommended)")->required();
    lc->add_option("--size", l->size, "side of the table (default 128)")->check(positive());
    lc->add_option("--visibility", l->visibility,
                   "Smith shadowing: separable (default; k = alpha / 2, Unreal's table) or "
                   "height-correlated (Filament's and glTF-IBL-Sampler's)");
    lc->add_flag("--force", l->force, "replace an existing output");
    addPrintingFlags(lc, l->print, "also print what the table holds");
    addExamples(lc, {{"envmap brdf-lut brdf.exr",
                      "128x128 float EXR: x = n.v, y = roughness, R = scale, G = bias of F0"},
                     {"envmap brdf-lut dfg.exr --size 64 --visibility height-correlated",
                      "the table Filament and glTF viewers sample"}});
    commands.push_back({lc, [l] {
                            WriteOptions wo;
                            wo.overwrite = l->force;
                            attach(wo, l->print.quiet);
                            BrdfLutOptions bo;
                            bo.size = l->size;
                            bo.visibility = parseOption<SmithVisibility>(
                                "--visibility", l->visibility, parseSmithVisibility,
                                smithVisibilityNames());
                            const BrdfLutReport r = writeBrdfLut(l->output, bo, wo);
                            if (l->print.json) {
                                nlohmann::ordered_json j;
                                j["output"] = l->output;
                                j["size"] = l->size;
                                j["visibility"] = smithVisibilityName(bo.visibility);
                                j["holds"] = r.holds;
                                std::cout << j.dump(2) << "\n";
                            } else if (!l->print.quiet) {
                                if (l->print.verbose) std::printf("%s\n", r.holds.c_str());
                                std::printf("%s\n", l->output.c_str());
                            }
                            return 0;
                        }});
}

}  // namespace envmap::cli
