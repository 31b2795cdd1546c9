// Batch conversion for asset pipelines: a JSON manifest of jobs (schema in docs/batch.md),
// validated before any work starts, run in parallel within a core and memory budget,
// incrementally (a job whose outputs are newer than its input and carry the same options
// hash is skipped), with failures isolated per job, and sharded across machines by a
// stable hash of each job's output path.
#pragma once

#include <envmap/core/error.h>
#include <envmap/tasks/convert.h>

#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace envmap {

// One conversion of the manifest, after defaults, glob expansion and path templates.
struct BatchJob {
    int manifestIndex = 0;             // position in "jobs" (0-based)
    std::string input;                 // one file (or a {face} / {half} pattern)
    std::string output;                // expanded template (may still hold {face} / {half})
    std::vector<std::string> outputs;  // the files the job makes
    ConvertOptions convert;
    std::string optionsHash;    // of everything that determines the outputs' pixels
    size_t estimatedBytes = 0;  // decoded input + output, for the memory budget
};

// The shard (0..count-1) a job belongs to: FNV-1a of its output path, modulo count.
int shardOf(const BatchJob& job, int count);

struct BatchOptions {
    int jobs = 1;           // jobs at once; threads per job = cores / jobs unless set
    size_t maxMemory = 0;   // budget for all running jobs (0: half the RAM)
    bool force = false;     // redo jobs that are up to date
    bool dryRun = false;    // decide, but do not run
    bool failFast = false;  // start no job after one has failed
    int shardIndex = 0, shardCount = 1;
    // The files of the run that no output may replace (batchInputs); null: the jobs' inputs.
    std::shared_ptr<const InputFiles> inputs;
    // Where the jobs register their temporaries (temporary_files.h); null: nowhere.
    TemporaryFiles* temporaries = nullptr;
    // How a failed job's Error becomes JobResult::error (default: what()), so that a front
    // end can name its remedy in its own words.
    std::function<std::string(const Error&)> describeError;
    // Called (serialized) when a job starts or ends.
    std::function<void(int done, int total, int running, const std::string& current)> progress;
};

enum class JobStatus { Done, Skipped, Failed, WouldRun, NotRun };
const char* jobStatusName(JobStatus s);  // done skipped failed would-run not-run
std::optional<JobStatus> parseJobStatus(const std::string& name);

struct JobResult {
    int manifestIndex = 0;
    std::string input;
    std::vector<std::string> outputs;
    JobStatus status = JobStatus::NotRun;
    std::string reason;  // why skipped / run ("up to date", "options changed", ...)
    std::string error;
    std::vector<std::string> notices;  // not errors: e.g. a stale temporary removed
    double seconds = 0;
    double relativeFluxDifference = 0;
};

struct BatchResult {
    std::vector<JobResult> jobs;  // this shard's jobs, in manifest order
    int done = 0, skipped = 0, failed = 0, notRun = 0;
    double seconds = 0;
    int shardIndex = 0, shardCount = 1;
    // Where the run happened, as the caller describes it (host, pid, scheduler job and task
    // ids): written into the report as "context".
    std::map<std::string, std::string> context;
};

// Every input of every job (all shards), and `extra` (the manifest, say).
std::shared_ptr<InputFiles> batchInputs(const std::vector<BatchJob>& jobs,
                                        const std::vector<std::string>& extra);

// Throws Error(Usage) before any work when a job's output is an input of the run (another
// job's input, say: job 0 a -> b and job 1 b -> a would destroy b). A job replaces an
// existing output only if envmap made it (madeByEnvmap), unless `force`.
BatchResult runBatch(const std::vector<BatchJob>& jobs, const BatchOptions& options);

std::string toJson(const BatchResult& r);

// The shard K (of `count`) from the scheduler's environment: SLURM_ARRAY_TASK_ID or
// JOB_COMPLETION_INDEX (Kubernetes Indexed Jobs), modulo `count`. Any `count` consecutive
// indices therefore cover every shard once: --array=0-3 and --array=1-4 alike, and a task
// resubmitted alone (--array=2, whose SLURM_ARRAY_TASK_MIN is 2) keeps its shard. -1 when
// neither variable is set. Throws Error(Usage) when the array has more tasks than shards
// (SLURM_ARRAY_TASK_COUNT > count: tasks would repeat shards) or the index is not a
// number.
int shardIndexFromEnvironment(int count);

}  // namespace envmap
