// Shards from the scheduler's environment, and the merge of the shards' reports: totals,
// failures with their messages, missing shards, jobs that ran twice.
#include <envmap/core/error.h>
#include <envmap/tasks/batch_reports.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

namespace fs = std::filesystem;
using namespace envmap;

namespace {

// Sets the scheduler's variables for one scope (and clears the others).
struct Env {
    explicit Env(std::initializer_list<std::pair<const char*, const char*>> vars) {
        clear();
        for (const auto& [k, v] : vars) ::setenv(k, v, 1);
    }
    ~Env() { clear(); }
    static void clear() {
        for (const char* v : {"SLURM_ARRAY_TASK_ID", "SLURM_ARRAY_TASK_MIN",
                              "SLURM_ARRAY_TASK_COUNT", "JOB_COMPLETION_INDEX"})
            ::unsetenv(v);
    }
};

BatchResult shard(int index, int count, std::vector<std::pair<int, JobStatus>> jobs,
                  double seconds) {
    BatchResult r;
    r.shardIndex = index;
    r.shardCount = count;
    r.seconds = seconds;
    for (const auto& [k, s] : jobs) {
        JobResult j;
        j.manifestIndex = k;
        j.input = "in" + std::to_string(k) + ".exr";
        j.outputs = {"out" + std::to_string(k) + ".exr"};
        j.status = s;
        j.seconds = 0.5;
        if (s == JobStatus::Failed) j.error = j.input + ": truncated";
        r.jobs.push_back(j);
    }
    return r;
}

struct Reports {
    fs::path dir = fs::temp_directory_path() / ("envmap-reports-" + std::to_string(::getpid()));
    Reports() { fs::create_directories(dir); }
    ~Reports() { fs::remove_all(dir); }
    std::string write(const std::string& name, const BatchResult& r) {
        const std::string p = (dir / name).string();
        std::ofstream(p) << toJson(r);
        return p;
    }
};

}  // namespace

TEST(Shards, AnyNConsecutiveArrayIndicesCoverEveryShardOnce) {
    for (int first : {0, 1, 5}) {
        std::vector<int> seen(4, 0);
        for (int id = first; id < first + 4; ++id) {
            const std::string s = std::to_string(id), min = std::to_string(first);
            Env e({{"SLURM_ARRAY_TASK_ID", s.c_str()},
                   {"SLURM_ARRAY_TASK_MIN", min.c_str()},
                   {"SLURM_ARRAY_TASK_COUNT", "4"}});
            ++seen[shardIndexFromEnvironment(4)];
        }
        EXPECT_EQ(seen, std::vector<int>(4, 1)) << "--array=" << first << "-" << first + 3;
    }
    {  // a task resubmitted alone keeps its shard (its SLURM_ARRAY_TASK_MIN is itself)
        Env e({{"SLURM_ARRAY_TASK_ID", "2"},
               {"SLURM_ARRAY_TASK_MIN", "2"},
               {"SLURM_ARRAY_TASK_COUNT", "1"}});
        EXPECT_EQ(shardIndexFromEnvironment(4), 2);
    }
    {
        Env e({{"SLURM_ARRAY_TASK_ID", "3"}, {"SLURM_ARRAY_TASK_COUNT", "8"}});
        EXPECT_THROW(shardIndexFromEnvironment(4), Error);  // 8 tasks, 4 shards
    }
    {
        Env e({{"SLURM_ARRAY_TASK_ID", "x1"}});
        EXPECT_THROW(shardIndexFromEnvironment(4), Error);
    }
    {
        Env e({{"JOB_COMPLETION_INDEX", "6"}});
        EXPECT_EQ(shardIndexFromEnvironment(4), 2);
    }
    {
        Env e({});
        EXPECT_EQ(shardIndexFromEnvironment(4), -1);
    }
}

TEST(MergeReports, TotalsFailuresAndTimesOfAllShards) {
    Reports d;
    const std::vector<std::string> paths = {
        d.write("s0.json", shard(0, 3, {{0, JobStatus::Done}, {3, JobStatus::Done}}, 2.0)),
        d.write("s1.json", shard(1, 3, {{1, JobStatus::Failed}, {4, JobStatus::Skipped}}, 3.5)),
        d.write("s2.json", shard(2, 3, {{2, JobStatus::Done}}, 1.0))};
    const MergedReport m = mergeReports(paths);
    EXPECT_EQ(m.shardCount, 3);
    EXPECT_TRUE(m.missingShards.empty());
    EXPECT_TRUE(m.ranTwice.empty());
    ASSERT_EQ(m.jobs.size(), 5u);
    for (int k = 0; k < 5; ++k) EXPECT_EQ(m.jobs[k].manifestIndex, k);  // manifest order
    EXPECT_EQ(m.done, 3);
    EXPECT_EQ(m.failed, 1);
    EXPECT_EQ(m.skipped, 1);
    EXPECT_DOUBLE_EQ(m.jobSeconds, 2.5);
    EXPECT_DOUBLE_EQ(m.longestShard, 3.5);
    EXPECT_EQ(m.jobs[1].error, "in1.exr: truncated");
    EXPECT_FALSE(m.ok());
    const std::string text = toText(m);
    EXPECT_NE(text.find("failed    job 1: in1.exr: in1.exr: truncated"), std::string::npos) << text;
}

TEST(MergeReports, MissingShardsAndJobsRunTwiceAreFlagged) {
    Reports d;
    const MergedReport m = mergeReports(
        {d.write("a.json", shard(0, 4, {{0, JobStatus::Done}, {4, JobStatus::Done}}, 1)),
         d.write("b.json", shard(2, 4, {{4, JobStatus::Done}, {2, JobStatus::Skipped}}, 1))});
    EXPECT_EQ(m.missingShards, (std::vector<int>{1, 3}));
    EXPECT_EQ(m.ranTwice, std::vector<std::string>{"out4.exr"});
    EXPECT_FALSE(m.ok());
    // A rerun's "skipped" does not hide the first run's "done".
    const MergedReport r =
        mergeReports({d.write("c.json", shard(0, 1, {{0, JobStatus::Skipped}}, 1)),
                      d.write("d.json", shard(0, 1, {{0, JobStatus::Done}}, 1))});
    ASSERT_EQ(r.jobs.size(), 1u);
    EXPECT_EQ(r.jobs[0].status, JobStatus::Done);
    EXPECT_TRUE(r.ok());
}

TEST(MergeReports, JobsOfOneGlobEntryAreKnownByTheirOutputs) {
    // One manifest entry "in/*.exr" makes several jobs with the same manifest index.
    Reports d;
    BatchResult a = shard(0, 2, {{0, JobStatus::Done}}, 1),
                b = shard(1, 2, {{0, JobStatus::Done}}, 1);
    b.jobs[0].input = "in/other.exr";
    b.jobs[0].outputs = {"out/other.exr"};
    const MergedReport m = mergeReports({d.write("a.json", a), d.write("b.json", b)});
    EXPECT_EQ(m.jobs.size(), 2u);
    EXPECT_EQ(m.done, 2);
    EXPECT_TRUE(m.ranTwice.empty());
    EXPECT_TRUE(m.ok());
}

TEST(MergeReports, BadReportsNameTheFile) {
    Reports d;
    const std::string junk = (d.dir / "junk.json").string();
    std::ofstream(junk) << "{\"not\": \"a report\"}";
    try {
        mergeReports({junk});
        FAIL();
    } catch (const Error& e) {
        EXPECT_EQ(e.kind(), ErrorKind::Input);
        EXPECT_NE(std::string(e.what()).find(junk), std::string::npos);
    }
    const std::string a = d.write("a.json", shard(0, 2, {}, 1));
    const std::string b = d.write("b.json", shard(0, 3, {}, 1));
    EXPECT_THROW(mergeReports({a, b}), Error);  // 2 shards or 3?
    EXPECT_THROW(mergeReports({(d.dir / "none.json").string()}), Error);
}
