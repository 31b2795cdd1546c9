// envmap info: layout, size, channels, value range, NaN/Inf count and flux (describeFile).
#include <envmap/frontend/convert_args.h>
#include <envmap/tasks/info.h>

#include <iostream>
#include <memory>

#include "../cli.h"

namespace envmap::cli {
namespace {

struct Args {
    std::string path, from, convention, arrangement, maxMemory;
    Printing print;
};

int run(const Args& a) {
    const size_t budget = a.maxMemory.empty() ? 0 : parseByteSize(a.maxMemory, "--max-memory");
    Progress progress(!a.print.quiet && !a.print.json);
    const FileReport r = describeFile(a.path, parseLayoutHints(a.from, a.convention, a.arrangement),
                                      budget, progress.steps());
    if (a.print.json)
        std::cout << toJson(r) << "\n";
    else if (!a.print.quiet)
        std::cout << toText(r, a.print.verbose)
                  << (r.candidates.empty()
                          ? ""
                          : std::string("  (envmap info FILE --from ") +
                                layoutName(r.candidates[0]) + " reads it as one)\n");
    return 0;
}

}  // namespace

void addInfo(CLI::App& app, Commands& commands) {
    auto a = std::make_shared<Args>();
    auto* c = app.add_subcommand(
        "info", "print the layout, size, channels, value range, NaN/Inf count and flux");
    c->add_option("FILE", a->path, "environment map (or a {face} / {half} pattern)")->required();
    c->add_option("--from", a->from, "layout, overriding detection");
    c->add_option("--from-convention", a->convention,
                  "convention: " + joinNames(conventionNames()));
    c->add_option("--from-arrangement", a->arrangement, "cube arrangement");
    c->add_option("--max-memory", a->maxMemory,
                  "memory budget for the decoded image, e.g. 2G (default: half the RAM)");
    addPrintingFlags(c, a->print, "also print the file's attributes (its metadata)");
    addExamples(c, {{"envmap info sky.hdr", "layout, size, range, NaN/Inf count and flux"},
                    {"envmap info 'faces/sky_{face}.exr' --json", "six face files as one cube"},
                    {"envmap info probe.hdr --from angular", "a square probe, its layout named"}});
    commands.push_back({c, [a] { return run(*a); }});
}

}  // namespace envmap::cli
