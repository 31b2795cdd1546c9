// envmap batch: the conversions of a JSON manifest (loadManifest, runBatch).
#include <envmap/frontend/convert_args.h>
#include <envmap/frontend/manifest.h>
#include <envmap/frontend/messages.h>
#include <envmap/tasks/batch.h>
#include <envmap/tasks/batch_reports.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <memory>

#include "../cli.h"

namespace envmap::cli {
namespace {

struct Args {
    std::vector<std::string> files;  // the manifest, or the reports with --merge-reports
    std::string maxMemory, report, shard;
    int jobs = 1;
    bool force = false, dryRun = false, failFast = false, quiet = false, merge = false;
};

// Where this run happens, for the report: enough to tell shards, reruns and hosts apart.
std::map<std::string, std::string> runContext() {
    std::map<std::string, std::string> c;
    char host[256] = {};
    if (::gethostname(host, sizeof host - 1) == 0) c["host"] = host;
    c["pid"] = std::to_string(::getpid());
    for (const char* v : {"SLURM_JOB_ID", "SLURM_ARRAY_JOB_ID", "SLURM_ARRAY_TASK_ID",
                          "SLURM_RESTART_COUNT", "JOB_COMPLETION_INDEX"})
        if (const char* value = std::getenv(v)) c[v] = value;
    return c;
}

int runMerge(const Args& a) {
    WriteOptions wo;
    wo.overwrite = true;
    wo.replaceOnlyOwnFiles = !a.force;
    auto inputs = std::make_shared<InputFiles>();
    inputs->add(a.files);
    wo.inputs = inputs;
    attach(wo, a.quiet);
    if (!a.report.empty()) checkOutput(a.report, wo);
    const MergedReport m = mergeReports(a.files);
    if (!a.report.empty()) {
        writeTextFile(a.report, toJson(m) + "\n", wo);
    }
    if (!a.quiet) std::printf("%s", toText(m).c_str());
    return m.ok() ? 0 : 1;
}

// "K/N", or "/N" with K from the scheduler's environment.
void parseShard(const std::string& s, int* k, int* n) {
    const size_t slash = s.find('/');
    try {
        if (slash == std::string::npos) throw std::invalid_argument(s);
        *n = std::stoi(s.substr(slash + 1));
        if (*n < 1) throw std::invalid_argument(s);
        if (slash == 0) {
            *k = shardIndexFromEnvironment(*n);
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
    if (a.merge) return runMerge(a);
    if (a.files.size() != 1)
        throw Error(ErrorKind::Usage,
                    "batch takes one manifest (several files only with "
                    "--merge-reports)");
    const std::vector<BatchJob> jobs = loadManifest(a.files[0]);
    BatchOptions o;
    o.inputs = batchInputs(jobs, {a.files[0]});
    // The report of an earlier run is replaced, as the jobs' own outputs are; any other
    // file only with --force.
    WriteOptions reportWrite;
    reportWrite.overwrite = true;
    reportWrite.replaceOnlyOwnFiles = !a.force;
    reportWrite.inputs = o.inputs;
    attach(reportWrite, a.quiet);
    if (!a.report.empty()) checkOutput(a.report, reportWrite);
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
    BatchResult r = runBatch(jobs, o);
    r.context = runContext();
    if (tty) std::fprintf(stderr, "\r\033[K");
    if (!a.report.empty()) writeTextFile(a.report, toJson(r) + "\n", reportWrite);
    for (const JobResult& j : r.jobs) {
        if (!a.quiet)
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
    c->add_option("MANIFEST", a->files, "the manifest (with --merge-reports: the shards' reports)")
        ->required();
    c->add_flag("--merge-reports", a->merge,
                "merge the --report files of a sharded run into one summary (--report OUT); "
                "exit 1 when a job failed, a shard has no report or a job ran twice");
    c->add_option("-j,--jobs", a->jobs, "jobs at once (threads per job: cores / jobs)");
    c->add_option("--max-memory", a->maxMemory,
                  "memory budget of all running jobs, e.g. 8G (default: half the RAM)");
    c->add_flag("--force", a->force,
                "redo jobs whose outputs are up to date; replace outputs and a --report that "
                "envmap did not make");
    c->add_flag("--dry-run", a->dryRun, "list what would run and what is up to date");
    c->add_flag("--fail-fast", a->failFast, "start no new job after a failure");
    c->add_option("--report", a->report, "write per-job status, timing and errors as JSON");
    c->add_option("--shard", a->shard,
                  "K/N: run only the jobs of shard K of N (by a hash of the output path); /N "
                  "takes K from SLURM_ARRAY_TASK_ID or JOB_COMPLETION_INDEX");
    c->add_flag("-q,--quiet", a->quiet, "print nothing but errors");
    addExamples(c, {{"envmap batch jobs.json -j 2 --report report.json",
                     "run the manifest's jobs two at a time; status, times and errors as JSON"},
                    {"envmap batch jobs.json --dry-run", "what would run, and what is up to date"},
                    {"envmap batch jobs.json --shard /8",
                     "this array task's eighth of the jobs (SLURM_ARRAY_TASK_ID)"}});
    commands.push_back({c, [a] { return run(*a); }});
}

}  // namespace envmap::cli
