// envmap analyze: texel solid angle, angular resolution and anisotropy of a layout or a
// file, heatmaps and the HTML report (analyze).
#include <envmap/frontend/convert_args.h>
#include <envmap/tasks/analyze.h>

#include <cstdio>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>

#include "../cli.h"

namespace envmap::cli {
namespace {

struct Args {
    std::string subject, convention, arrangement, from, fromConvention, fromArrangement, match,
        matchBy = "worst", quantity = "solid-angle", heatmap, heatmapSphere, report, layouts,
        texels = "6M";
    int size = 0, width = 0, threads = 0, sphereWidth = 1024;
    Printing print;
    bool force = false;
};

std::vector<LayoutKind> parseLayoutList(const std::string& list) {
    std::vector<LayoutKind> v;
    std::stringstream ss(list);
    std::string part;
    while (std::getline(ss, part, ','))
        v.push_back(parseOption<LayoutKind>("--layouts", part, parseLayoutName, layoutNames()));
    return v;
}

int run(const Args& a) {
    AnalyzeOptions o;
    o.subject = a.subject;
    o.size = a.width > 0 ? a.width / 2 : a.size;
    const PresetChoice preset = parsePreset(a.convention, a.arrangement);
    o.convention = preset.convention;
    o.arrangement = preset.arrangement;
    o.hints = parseLayoutHints(a.from, a.fromConvention, a.fromArrangement);
    if (!a.match.empty())
        o.match = parseOption<LayoutKind>("--match", a.match, parseLayoutName, layoutNames());
    o.matchBy = a.matchBy == "median" ? MatchCriterion::Median : MatchCriterion::Worst;
    if (a.matchBy != "median" && a.matchBy != "worst")
        throw Error(ErrorKind::Usage,
                    "--match-by: unknown value '" + a.matchBy + "' (one of: worst, median)");
    o.quantity = parseOption<Quantity>("--quantity", a.quantity, parseQuantity, quantityNames());
    o.heatmap = a.heatmap;
    o.heatmapSphere = a.heatmapSphere;
    if (a.sphereWidth < 2 || a.sphereWidth % 2)
        throw Error(ErrorKind::Usage, "--sphere-width must be even and positive");
    o.sphereWidth = a.sphereWidth;
    o.reportDir = a.report;
    if (!a.layouts.empty()) o.reportLayouts = parseLayoutList(a.layouts);
    o.reportTexels = parseTexelCount(a.texels, "--texels");
    // A report compares the cube in the arrangement asked for, else in 3x2 and hcross.
    if (!a.arrangement.empty()) o.reportArrangements = {preset.arrangement};
    o.write.overwrite = a.force;
    attach(o.write, a.print.quiet);
    o.threads = a.threads;
    Progress progress(!a.print.quiet && !a.print.json);
    o.progress = progress.steps();
    const AnalyzeResult r = analyze(o);
    if (a.print.json) {
        nlohmann::ordered_json j;
        if (r.analysis) j = nlohmann::ordered_json::parse(toJson(*r.analysis));
        if (r.matched)
            j["match"] = {{"layout", layoutName(r.matched->kind)},
                          {"criterion", a.matchBy},
                          {"size", r.matched->size()},
                          {"width", r.matched->width},
                          {"height", r.matched->height}};
        if (!r.verdict.empty()) j["verdict"] = r.verdict;
        if (!r.written.empty()) j["written"] = r.written;
        std::cout << j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) << "\n";
        return 0;
    }
    if (a.print.quiet) return 0;
    if (r.analysis) std::cout << toText(*r.analysis);
    if (r.matched)
        std::printf("  %-26s %s (size %d)\n", ("to match (" + a.matchBy + ")").c_str(),
                    r.matched->describe().c_str(), r.matched->size());
    for (const auto& f : r.written) std::printf("%s\n", f.c_str());
    if (!r.verdict.empty()) std::printf("%s\n", r.verdict.c_str());
    return 0;
}

}  // namespace

void addAnalyze(CLI::App& app, Commands& commands) {
    auto a = std::make_shared<Args>();
    auto* c = app.add_subcommand(
        "analyze", "texel solid angle, angular resolution and anisotropy of a layout or a file");
    c->add_option("SUBJECT", a->subject,
                  "a layout (" + joinNames(layoutNames()) + ") or an environment-map file");
    c->add_option("--size", a->size, "layout size (lat-long height; face / disc / square side)")
        ->check(positive());
    c->add_option("--width", a->width, "lat-long width (height = width / 2)")->check(positive());
    c->add_option("--convention", a->convention, joinNames(conventionNames()) + " (default gl)");
    c->add_option("--arrangement", a->arrangement,
                  "cube arrangement (default hcross; a --report compares 3x2 and hcross unless "
                  "given)");
    c->add_option("--from", a->from, "a file's layout, overriding detection");
    c->add_option("--from-convention", a->fromConvention, "a file's convention");
    c->add_option("--from-arrangement", a->fromArrangement, "a file's cube arrangement");
    c->add_option("--match", a->match,
                  "also print the size of this layout that matches the angular resolution");
    c->add_option("--match-by", a->matchBy, "worst (default: the coarsest texel) or median");
    c->add_option("--quantity", a->quantity,
                  "heatmap quantity: solid-angle (default), anisotropy, resolution");
    c->add_option("--heatmap", a->heatmap, "write a false-colour PNG over the layout's image");
    c->add_option("--heatmap-sphere", a->heatmapSphere, "write the same on a common lat-long grid");
    c->add_option("--sphere-width", a->sphereWidth,
                  "width of the --heatmap-sphere lat-long grid (default 1024)");
    c->add_option("--report", a->report,
                  "write DIR/index.html comparing layouts at a texel budget");
    c->add_option("--layouts", a->layouts, "layouts of the report, comma-separated (default all)");
    c->add_option("--texels", a->texels,
                  "texel budget of the report: 6000000, 4M (SI), 4Mi (binary) or 2048x2048 "
                  "(default 6M)");
    c->add_option("--threads", a->threads, "worker threads (default: all cores)")
        ->check(CLI::Range(0, kMaxThreads));
    addPrintingFlags(c, a->print, "(the analysis is always printed in full)");
    c->add_flag("--force", a->force, "replace existing heatmaps and report files");
    addExamples(c, {{"envmap analyze cube --size 1024", "solid angle, resolution and anisotropy"},
                    {"envmap analyze sky.hdr --match cube", "the cube size that keeps its detail"},
                    {"envmap analyze --report layouts --texels 2048x2048",
                     "layouts/index.html: which layout keeps the most resolution for 4Mi texels"}});
    commands.push_back({c, [a] { return run(*a); }});
}

}  // namespace envmap::cli
