// envmap batch: the conversions of a JSON manifest (loadManifest, runBatch).
#include <envmap/frontend/convert_args.h>
#include <envmap/frontend/manifest.h>
#include <envmap/frontend/messages.h>
#include <envmap/tasks/batch.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <memory>

#include "../cli.h"

namespace envmap::cli {
namespace {

struct Args {
    std::string manifest, maxMemory, report, shard;
    int jobs = 1;
    bool force = false, dryRun = false, failFast = false, quiet = false;
};

// "K/N", or "/N" with K from the scheduler's environment.
void parseShard(const std::string& s, int* k, int* n) {
    const size_t slash = s.find('/');
    try {
        if (slash == std::string::npos) throw std::invalid_argument(s);
        *n = std::stoi(s.substr(slash + 1));
        if (slash == 0) {
            *k = shardIndexFromEnvironment();
            if (*k < 0)
                throw Error(ErrorKind::Usage,
                            "--shard /N: neither SLURM_ARRAY_TASK_ID nor JOB_COMPLETION_INDEX is "
                            "set");
        } else {
            *k = std::stoi(s.substr(0, slash));
        }
    } catch (const Error&) {
        throw;
    } catch (...) {
        throw Error(ErrorKind::Usage, "--shard: '" + s + "' is not K/N (or /N)");
    }
}

int run(const Args& a) {
    const std::vector<BatchJob> jobs = loadManifest(a.manifest);
    BatchOptions o;
    o.jobs = a.jobs;
    if (a.jobs < 1) throw Error(ErrorKind::Usage, "-j must be at least 1");
    if (!a.maxMemory.empty()) o.maxMemory = parseByteSize(a.maxMemory, "--max-memory");
    o.force = a.force;
    o.dryRun = a.dryRun;
    o.failFast = a.failFast;
    o.temporaries = &temporaries();
    o.describeError = [](const Error& e) { return describe(e, Vocabulary::Manifest); };
    if (!a.shard.empty()) parseShard(a.shard, &o.shardIndex, &o.shardCount);
    const bool tty = !a.quiet && isatty(2);
    const auto start = std::chrono::steady_clock::now();
    if (tty)
        o.progress = [&](int done, int total, int running, const std::string& current) {
            const double t =
                std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
            const double eta = done > 0 ? t / done * (total - done) : 0;
            std::fprintf(stderr, "\r\033[K  [%d/%d] %d running, ETA %.0f s %s", done, total,
                         running, eta, current.c_str());
        };
    const BatchResult r = runBatch(jobs, o);
    if (tty) std::fprintf(stderr, "\r\033[K");
    if (!a.report.empty()) {
        WriteOptions wo;
        wo.overwrite = true;
        attach(wo);
        writeTextFile(a.report, toJson(r) + "\n", wo);
    }
    for (const JobResult& j : r.jobs) {
        for (const std::string& n : j.notices)
            std::fprintf(stderr, "envmap: job %d: %s\n", j.manifestIndex, n.c_str());
        const std::string out = j.outputs.size() == 1 ? j.outputs[0] : j.outputs[0] + " ...";
        if (j.status == JobStatus::Failed)
            std::fprintf(stderr, "envmap: job %d: %s\n", j.manifestIndex, j.error.c_str());
        else if (!a.quiet)
            std::printf("%-9s %s (%s%s)\n", jobStatusName(j.status), out.c_str(), j.reason.c_str(),
                        j.status == JobStatus::Done
                            ? (", " + std::to_string(j.seconds).substr(0, 5) + " s").c_str()
                            : "");
    }
    if (!a.quiet)
        std::printf("%zu jobs: %d done, %d skipped, %d failed, %d not run, %.2f s\n", r.jobs.size(),
                    r.done, r.skipped, r.failed, r.notRun, r.seconds);
    return r.failed > 0 ? 1 : 0;
}

}  // namespace

void addBatch(CLI::App& app, Commands& commands) {
    auto a = std::make_shared<Args>();
    auto* c = app.add_subcommand("batch", "run the conversions of a JSON manifest (docs/batch.md)");
    c->add_option("MANIFEST", a->manifest, "the manifest")->required();
    c->add_option("-j,--jobs", a->jobs, "jobs at once (threads per job: cores / jobs)");
    c->add_option("--max-memory", a->maxMemory,
                  "memory budget of all running jobs, e.g. 8G (default: half the RAM)");
    c->add_flag("--force", a->force, "redo jobs whose outputs are up to date");
    c->add_flag("--dry-run", a->dryRun, "list what would run and what is up to date");
    c->add_flag("--fail-fast", a->failFast, "start no new job after a failure");
    c->add_option("--report", a->report, "write per-job status, timing and errors as JSON");
    c->add_option("--shard", a->shard,
                  "K/N: run only the jobs of shard K of N (by a hash of the output path); /N "
                  "takes K from SLURM_ARRAY_TASK_ID or JOB_COMPLETION_INDEX");
    c->add_flag("-q,--quiet", a->quiet, "print nothing but errors");
    commands.push_back({c, [a] { return run(*a); }});
}

}  // namespace envmap::cli
