// Running a batch: shard selection, up-to-date checks, the job pool under core and memory
// budgets, failure isolation, the JSON report.
#include <envmap/core/detail/hash.h>
#include <envmap/core/detail/name_table.h>
#include <envmap/core/detail/stopwatch.h>
#include <envmap/core/error.h>
#include <envmap/core/parallel.h>
#include <envmap/io/face_patterns.h>
#include <envmap/io/image_io.h>
#include <envmap/tasks/batch.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdlib>
#include <filesystem>
#include <mutex>
#include <nlohmann/json.hpp>
#include <thread>

namespace fs = std::filesystem;

namespace envmap {
namespace {

// Why the job must run, or "" when its outputs are up to date.
std::string needsRun(const BatchJob& job) {
    std::error_code ec;
    fs::file_time_type newestInput = fs::file_time_type::min();
    for (const std::string& in : patternFiles(job.input)) {
        const auto t = fs::last_write_time(in, ec);
        if (ec) return "input not found";
        newestInput = std::max(newestInput, t);
    }
    for (const std::string& out : job.outputs) {
        const auto t = fs::last_write_time(out, ec);
        if (ec) return "output missing";
        if (t < newestInput) return "input is newer";
        std::string hash;
        try {
            hash = readAttribute(out, "envmap:batch_options_hash");
        } catch (const Error&) {
            return "output unreadable";
        }
        if (hash.empty()) return "output holds no options hash (format keeps no metadata)";
        if (hash != job.optionsHash) return "options changed";
    }
    return "";
}

}  // namespace

namespace {
constexpr Named<JobStatus> kStatuses[] = {{JobStatus::Done, "done"},
                                          {JobStatus::Skipped, "skipped"},
                                          {JobStatus::Failed, "failed"},
                                          {JobStatus::WouldRun, "would-run"},
                                          {JobStatus::NotRun, "not-run"}};
}  // namespace

const char* jobStatusName(JobStatus s) {
    return nameIn(kStatuses, s);
}
std::optional<JobStatus> parseJobStatus(const std::string& name) {
    return parseIn(kStatuses, name);
}

int shardOf(const BatchJob& job, int count) {
    return count <= 1 ? 0 : static_cast<int>(fnv1a(job.output) % static_cast<uint64_t>(count));
}

namespace {
long environmentNumber(const char* name, const char* value) {
    try {
        size_t used = 0;
        const long v = std::stol(value, &used);
        if (used == std::string(value).size() && v >= 0) return v;
    } catch (...) {
    }
    throw Error(ErrorKind::Usage, std::string("$") + name + "='" + value + "' is not an index");
}
}  // namespace

int shardIndexFromEnvironment(int count) {
    if (count < 1) throw Error(ErrorKind::Usage, "the shard count must be at least 1");
    for (const char* name : {"SLURM_ARRAY_TASK_ID", "JOB_COMPLETION_INDEX"}) {
        const char* id = std::getenv(name);
        if (!id) continue;
        if (const char* n = std::getenv("SLURM_ARRAY_TASK_COUNT");
            n && std::string(name) == "SLURM_ARRAY_TASK_ID") {
            const long tasks = environmentNumber("SLURM_ARRAY_TASK_COUNT", n);
            if (tasks > count)
                throw Error(ErrorKind::Usage, "the array has " + std::to_string(tasks) +
                                                  " tasks for " + std::to_string(count) +
                                                  " shards: tasks would repeat shards");
        }
        return static_cast<int>(environmentNumber(name, id) % count);
    }
    return -1;
}

std::shared_ptr<InputFiles> batchInputs(const std::vector<BatchJob>& jobs,
                                        const std::vector<std::string>& extra) {
    auto inputs = std::make_shared<InputFiles>();
    inputs->add(extra);
    for (const BatchJob& j : jobs) inputs->add(j.input);
    return inputs;
}

BatchResult runBatch(const std::vector<BatchJob>& all, const BatchOptions& o) {
    if (o.shardCount < 1 || o.shardIndex < 0 || o.shardIndex >= o.shardCount)
        throw Error(ErrorKind::Usage, "shard " + std::to_string(o.shardIndex) + "/" +
                                          std::to_string(o.shardCount) + ": K must be in 0..N-1");
    const std::shared_ptr<const InputFiles> inputs = o.inputs ? o.inputs : batchInputs(all, {});
    for (const BatchJob& j : all)
        for (const std::string& out : j.outputs)
            if (const std::string in = inputs->find(out); !in.empty())
                throw Error(ErrorKind::Usage,
                            "job " + std::to_string(j.manifestIndex) + ": output " + out +
                                (in == out ? std::string(" is an input")
                                           : " is the same file as the input " + in) +
                                " of this run; envmap never overwrites its inputs");
    const auto t0 = std::chrono::steady_clock::now();
    std::vector<const BatchJob*> jobs;
    for (const BatchJob& j : all)
        if (shardOf(j, o.shardCount) == o.shardIndex) jobs.push_back(&j);

    BatchResult r;
    r.jobs.resize(jobs.size());
    std::vector<size_t> toRun;
    for (size_t k = 0; k < jobs.size(); ++k) {
        JobResult& jr = r.jobs[k];
        jr.manifestIndex = jobs[k]->manifestIndex;
        jr.input = jobs[k]->input;
        jr.outputs = jobs[k]->outputs;
        jr.reason = o.force ? "forced" : needsRun(*jobs[k]);
        if (jr.reason.empty()) {
            jr.status = JobStatus::Skipped;
            jr.reason = "up to date";
        } else {
            jr.status = o.dryRun ? JobStatus::WouldRun : JobStatus::NotRun;
            if (!o.dryRun) toRun.push_back(k);
        }
    }

    const int workers = std::max(1, std::min<int>(o.jobs, static_cast<int>(toRun.size())));
    const int threadsPerJob = std::max(1, resolveThreads(0) / std::max(1, o.jobs));
    const size_t budget = o.maxMemory ? o.maxMemory : defaultMemoryBudget();
    std::mutex m;
    std::condition_variable freed;
    size_t inUse = 0;
    int running = 0, finished = 0;
    std::atomic<size_t> next{0};
    std::atomic<bool> stop{false};
    auto report = [&](const std::string& current) {  // m held
        if (o.progress) o.progress(finished, static_cast<int>(toRun.size()), running, current);
    };
    auto worker = [&] {
        for (;;) {
            const size_t q = next.fetch_add(1);
            if (q >= toRun.size()) return;
            const size_t k = toRun[q];
            const BatchJob& job = *jobs[k];
            JobResult& jr = r.jobs[k];
            // A job waits until its memory estimate fits beside the running ones; alone it
            // always runs (convertFile checks its own budget).
            const size_t need = std::min(job.estimatedBytes, budget);
            {
                std::unique_lock<std::mutex> lock(m);
                freed.wait(lock, [&] { return stop || inUse == 0 || inUse + need <= budget; });
                if (stop) continue;  // NotRun
                inUse += need;
                ++running;
                report(job.input);
            }
            const auto s0 = std::chrono::steady_clock::now();
            try {
                ConvertOptions c = job.convert;
                // The job owns its outputs, which are stale; a file envmap did not make is in
                // the way unless forced.
                c.write.overwrite = true;
                c.write.replaceOnlyOwnFiles = !o.force;
                c.write.inputs = inputs;
                c.write.temporaries = o.temporaries;
                c.write.notice = [&](const std::string& n) {
                    std::lock_guard<std::mutex> lock(m);
                    jr.notices.push_back(n);
                };
                if (c.resample.threads == 0) c.resample.threads = threadsPerJob;
                const ConvertReport cr = convertFile(c);
                jr.status = JobStatus::Done;
                jr.relativeFluxDifference = cr.relativeFluxDifference;
            } catch (const Error& e) {
                jr.status = JobStatus::Failed;
                jr.error = o.describeError ? o.describeError(e) : e.what();
                if (o.failFast) stop = true;
            } catch (const std::exception& e) {
                jr.status = JobStatus::Failed;
                jr.error = e.what();
                if (o.failFast) stop = true;
            }
            jr.seconds =
                std::chrono::duration<double>(std::chrono::steady_clock::now() - s0).count();
            {
                std::lock_guard<std::mutex> lock(m);
                inUse -= need;
                --running;
                ++finished;
                report("");
            }
            freed.notify_all();
        }
    };
    // The calling thread is a worker; one the system refuses to start leaves its jobs to
    // the others.
    std::vector<std::thread> pool = startThreads(workers - 1, worker);
    worker();
    for (auto& t : pool) t.join();

    for (const JobResult& jr : r.jobs) {
        r.done += jr.status == JobStatus::Done;
        r.skipped += jr.status == JobStatus::Skipped;
        r.failed += jr.status == JobStatus::Failed;
        r.notRun += jr.status == JobStatus::NotRun || jr.status == JobStatus::WouldRun;
    }
    r.seconds = detail::secondsSince(t0);
    r.shardIndex = o.shardIndex;
    r.shardCount = o.shardCount;
    return r;
}

std::string toJson(const BatchResult& r) {
    nlohmann::ordered_json j;
    j["summary"] = {{"jobs", r.jobs.size()}, {"done", r.done},      {"skipped", r.skipped},
                    {"failed", r.failed},    {"not_run", r.notRun}, {"seconds", r.seconds}};
    j["shard"] = {{"index", r.shardIndex}, {"count", r.shardCount}};
    if (!r.context.empty()) j["context"] = r.context;
    j["jobs"] = nlohmann::ordered_json::array();
    for (const JobResult& jr : r.jobs) {
        nlohmann::ordered_json e = {{"job", jr.manifestIndex}, {"input", jr.input},
                                    {"outputs", jr.outputs},   {"status", jobStatusName(jr.status)},
                                    {"reason", jr.reason},     {"seconds", jr.seconds}};
        if (jr.status == JobStatus::Done) e["relative_flux_difference"] = jr.relativeFluxDifference;
        if (!jr.error.empty()) e["error"] = jr.error;
        if (!jr.notices.empty()) e["notices"] = jr.notices;
        j["jobs"].push_back(e);
    }
    return j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace);
}

}  // namespace envmap
