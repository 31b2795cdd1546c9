// envmap compare and envmap roundtrip: two maps (or a map and its round trip through
// another layout) over one equal-area set of directions (compareFiles, roundTripFile).
#include <envmap/frontend/convert_args.h>
#include <envmap/tasks/compare_files.h>

#include <cstdio>
#include <iostream>
#include <memory>

#include "../cli.h"

namespace envmap::cli {
namespace {

struct Args {
    std::string a, b, fromA, fromB, via, convention, arrangement, diff, metric = "rel-rmse";
    int grid = 0, size = 0, diffWidth = 1024, threads = 0;
    double peak = 0, failAbove = -1;
    bool json = false, force = false, quiet = false;
};

// Exit 3 when --fail-above is exceeded: distinct from errors (1) and usage (2).
int print(const Comparison& c, const Args& a) {
    if (a.json)
        std::cout << toJson(c) << "\n";
    else if (!a.quiet)
        std::cout << toText(c)
                  << (c.peaksDominate()
                          ? "      --fail-above takes --metric rel-rmse-without-peaks "
                            "or tonemapped-rmse to test those instead.\n"
                          : "");
    if (!a.diff.empty() && !a.json && !a.quiet) std::printf("%s\n", a.diff.c_str());
    const CompareMetric m =
        parseOption<CompareMetric>("--metric", a.metric, parseCompareMetric, compareMetricNames());
    if (a.failAbove >= 0 && !(c.worst(m) <= a.failAbove)) {
        std::fprintf(stderr, "envmap: %s %.4e exceeds --fail-above %.4e%s\n", compareMetricName(m),
                     c.worst(m), a.failAbove,
                     m == CompareMetric::RelativeRmse && c.peaksDominate()
                         ? " (the brightest directions hold most of the error: see the note)"
                         : "");
        return 3;
    }
    return 0;
}

void addCommonOptions(CLI::App* c, Args& a) {
    c->add_option("--grid", a.grid,
                  "side N of the N x N equal-area direction grid (default: twice the finer "
                  "map's texel count, at most 2048)");
    c->add_option("--peak", a.peak, "PSNR peak (default: the largest value of the first map)");
    c->add_option("--diff", a.diff, "write the difference (B - A) as a float lat-long EXR");
    c->add_option("--diff-width", a.diffWidth, "width of the --diff lat-long (default 1024)");
    c->add_option("--fail-above", a.failAbove,
                  "exit with status 3 when the worst channel's --metric exceeds this");
    c->add_option("--metric", a.metric,
                  "what --fail-above tests: rel-rmse (default), rel-rmse-without-peaks (the "
                  "brightest 0.1% of directions left out: a sun), tonemapped-rmse");
    c->add_option("--threads", a.threads, "worker threads (default: all cores)")
        ->check(CLI::Range(0, kMaxThreads));
    c->add_flag("--json", a.json, "JSON on stdout");
    c->add_flag("-q,--quiet", a.quiet, "print nothing but errors (the exit status still tells)");
    c->add_flag("--force", a.force, "replace an existing --diff output");
}

DifferenceOutput differenceOutput(const Args& a) {
    DifferenceOutput d;
    d.path = a.diff;
    d.width = a.diffWidth;
    d.write.overwrite = a.force;
    attach(d.write, a.quiet);
    return d;
}

CompareOptions compareOptions(const Args& a) {
    CompareOptions o;
    o.gridSize = a.grid;
    o.peak = a.peak;
    o.threads = a.threads;
    if (a.diffWidth < 2 || a.diffWidth % 2)
        throw Error(ErrorKind::Usage, "--diff-width must be even and positive");
    return o;
}

int runCompare(const Args& a) {
    CompareFilesOptions o;
    o.a = a.a;
    o.b = a.b;
    o.hintsA = parseLayoutHints(a.fromA, "", "");
    o.hintsB = parseLayoutHints(a.fromB, "", "");
    o.compare = compareOptions(a);
    o.difference = differenceOutput(a);
    Progress progress(!a.quiet && !a.json);
    o.progress = progress.steps();
    return print(compareFiles(o), a);
}

int runRoundTrip(const Args& a) {
    RoundTripOptions o;
    o.input = a.a;
    o.hints = parseLayoutHints(a.fromA, "", "");
    o.via = parseOption<LayoutKind>("--via", a.via, parseLayoutName, layoutNames());
    o.size = a.size;
    const PresetChoice preset = parsePreset(a.convention, a.arrangement);
    o.convention = preset.convention;
    o.arrangement = preset.arrangement;
    o.compare = compareOptions(a);
    o.difference = differenceOutput(a);
    Progress progress(!a.quiet && !a.json);
    o.progress = progress.steps();
    return print(roundTripFile(o), a);
}

}  // namespace

void addCompare(CLI::App& app, Commands& commands) {
    auto cmp = std::make_shared<Args>();
    auto* c = app.add_subcommand(
        "compare", "compare two environment maps in any layouts over a common set of directions");
    c->add_option("A", cmp->a, "first map (the reference)")->required();
    c->add_option("B", cmp->b, "second map")->required();
    c->add_option("--from-a", cmp->fromA, "layout of A, overriding detection");
    c->add_option("--from-b", cmp->fromB, "layout of B, overriding detection");
    addCommonOptions(c, *cmp);
    addExamples(c,
                {{"envmap compare sky.exr sky_cube.exr",
                  "errors and fluxes of the cube against the lat-long, per channel"},
                 {"envmap compare a.exr b.exr --diff diff.exr --fail-above 1e-3 --metric "
                  "rel-rmse-without-peaks",
                  "exit 3 when the maps differ apart from a sun; the difference as a lat-long"}});
    commands.push_back({c, [cmp] { return runCompare(*cmp); }});

    auto rt = std::make_shared<Args>();
    auto* r = app.add_subcommand(
        "roundtrip", "convert a map to another layout and back and report what it cost");
    r->add_option("FILE", rt->a, "environment map")->required();
    r->add_option("--via", rt->via, "layout to go through: " + joinNames(layoutNames()))
        ->required();
    r->add_option("--size", rt->size,
                  "size of the --via layout (default: keep the angular resolution)");
    r->add_option("--convention", rt->convention, "convention of the --via layout");
    r->add_option("--arrangement", rt->arrangement, "cube arrangement of the --via layout");
    r->add_option("--from", rt->fromA, "layout of FILE, overriding detection");
    addCommonOptions(r, *rt);
    addExamples(r, {{"envmap roundtrip sky.exr --via mirrorball",
                     "what a mirror ball of the same angular resolution loses"},
                    {"envmap roundtrip sky.exr --via cube --size 256 --json",
                     "the same through a 256-px cube, as JSON"}});
    commands.push_back({r, [rt] { return runRoundTrip(*rt); }});
}

}  // namespace envmap::cli
