// The reports of a sharded batch (one JSON file per shard, batch.h's toJson) merged into
// one summary: the step a scheduler runs after the array (SLURM --dependency=afterany).
#pragma once

#include <envmap/tasks/batch.h>

#include <string>
#include <vector>

namespace envmap {

// Reruns overwrite their shard's report; a job reported by several reports counts once,
// by its most decisive status (failed, then done, then skipped, then not run).
struct MergedReport {
    std::vector<std::string> reports;
    int shardCount = 0;              // as the reports state it (they must agree)
    std::vector<int> missingShards;  // shards 0..shardCount-1 with no report
    // Every job once, in manifest order (a glob entry's jobs by input). A job is known by
    // its first output: the manifest gives every output to one job only.
    std::vector<JobResult> jobs;
    std::vector<std::string> ranTwice;  // jobs (first outputs) done by more than one report
    int done = 0, skipped = 0, failed = 0, notRun = 0;
    double jobSeconds = 0;    // the sum of the jobs' own times (CPU-side cost)
    double longestShard = 0;  // the slowest shard's wall time (the array's critical path)
    bool ok() const { return failed == 0 && missingShards.empty() && ranTwice.empty(); }
};

// Throws Error(Input) naming the report that cannot be read or is not a batch report, and
// Error(Usage) when the reports disagree on the shard count.
MergedReport mergeReports(const std::vector<std::string>& paths);
std::string toJson(const MergedReport& m);
std::string toText(const MergedReport& m);

}  // namespace envmap
