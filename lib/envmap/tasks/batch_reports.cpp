#include <envmap/core/detail/name_table.h>
#include <envmap/core/error.h>
#include <envmap/tasks/batch_reports.h>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

namespace envmap {

namespace {

using nlohmann::json;

json readReport(const std::string& path) {
    std::ifstream f(path);
    if (!f) throw Error(ErrorKind::Input, path + ": cannot read the report");
    json j;
    try {
        f >> j;
    } catch (const json::exception& e) {
        throw Error(ErrorKind::Input, path + ": not valid JSON: " + e.what());
    }
    if (!j.is_object() || !j.contains("summary") || !j.contains("jobs") || !j["jobs"].is_array())
        throw Error(ErrorKind::Input, path + ": not an envmap batch report");
    return j;
}

// Failed beats done (a rerun that failed is news), done beats skipped, skipped beats the rest.
int rank(JobStatus s) {
    switch (s) {
        case JobStatus::Failed:
            return 4;
        case JobStatus::Done:
            return 3;
        case JobStatus::Skipped:
            return 2;
        case JobStatus::WouldRun:
            return 1;
        case JobStatus::NotRun:
            return 0;
    }
    return 0;
}

}  // namespace

MergedReport mergeReports(const std::vector<std::string>& paths) {
    if (paths.empty()) throw Error(ErrorKind::Usage, "no reports to merge");
    MergedReport m;
    m.reports = paths;
    std::set<int> shards;
    std::map<std::string, JobResult> jobs;  // by first output
    std::map<std::string, int> doneCount;
    for (const std::string& path : paths) {
        const json j = readReport(path);
        int index = 0, count = 1;
        if (j.contains("shard")) {
            index = j["shard"].value("index", 0);
            count = j["shard"].value("count", 1);
        }
        if (m.shardCount == 0) m.shardCount = count;
        if (count != m.shardCount)
            throw Error(ErrorKind::Usage, path + ": shard count " + std::to_string(count) +
                                              " differs from " + paths[0] + "'s " +
                                              std::to_string(m.shardCount));
        shards.insert(index);
        m.longestShard = std::max(m.longestShard, j["summary"].value("seconds", 0.0));
        for (const json& e : j["jobs"]) {
            JobResult r;
            try {
                r.manifestIndex = e.at("job").get<int>();
                r.input = e.value("input", "");
                r.outputs = e.value("outputs", std::vector<std::string>{});
                const auto status = parseJobStatus(e.at("status").get<std::string>());
                if (!status) throw std::invalid_argument("status");
                r.status = *status;
                r.reason = e.value("reason", "");
                r.error = e.value("error", "");
                r.seconds = e.value("seconds", 0.0);
                r.relativeFluxDifference = e.value("relative_flux_difference", 0.0);
                r.notices = e.value("notices", std::vector<std::string>{});
            } catch (const std::exception&) {
                throw Error(ErrorKind::Input, path + ": a job entry is not a batch report's");
            }
            const std::string key = r.outputs.empty() ? r.input : r.outputs[0];
            if (r.status == JobStatus::Done) ++doneCount[key];
            auto it = jobs.find(key);
            if (it == jobs.end() || rank(r.status) > rank(it->second.status)) jobs[key] = r;
        }
    }
    for (int k = 0; k < m.shardCount; ++k)
        if (!shards.count(k)) m.missingShards.push_back(k);
    for (const auto& [key, n] : doneCount)
        if (n > 1) m.ranTwice.push_back(key);
    for (auto& [key, r] : jobs) {
        m.done += r.status == JobStatus::Done;
        m.skipped += r.status == JobStatus::Skipped;
        m.failed += r.status == JobStatus::Failed;
        m.notRun += r.status == JobStatus::NotRun || r.status == JobStatus::WouldRun;
        m.jobSeconds += r.seconds;
        m.jobs.push_back(std::move(r));
    }
    std::stable_sort(m.jobs.begin(), m.jobs.end(), [](const JobResult& a, const JobResult& b) {
        return a.manifestIndex != b.manifestIndex ? a.manifestIndex < b.manifestIndex
                                                  : a.input < b.input;
    });
    return m;
}

std::string toJson(const MergedReport& m) {
    nlohmann::ordered_json j;
    j["summary"] = {{"jobs", m.jobs.size()},
                    {"done", m.done},
                    {"skipped", m.skipped},
                    {"failed", m.failed},
                    {"not_run", m.notRun},
                    {"job_seconds", m.jobSeconds},
                    {"longest_shard_seconds", m.longestShard}};
    j["shards"] = {{"count", m.shardCount}, {"missing", m.missingShards}};
    j["ran_twice"] = m.ranTwice;
    j["reports"] = m.reports;
    j["failures"] = nlohmann::ordered_json::array();
    j["jobs"] = nlohmann::ordered_json::array();
    for (const JobResult& r : m.jobs) {
        nlohmann::ordered_json e = {{"job", r.manifestIndex}, {"input", r.input},
                                    {"outputs", r.outputs},   {"status", jobStatusName(r.status)},
                                    {"reason", r.reason},     {"seconds", r.seconds}};
        if (!r.error.empty()) e["error"] = r.error;
        if (!r.notices.empty()) e["notices"] = r.notices;
        if (r.status == JobStatus::Failed)
            j["failures"].push_back(
                {{"job", r.manifestIndex}, {"input", r.input}, {"error", r.error}});
        j["jobs"].push_back(e);
    }
    return j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace);
}

std::string toText(const MergedReport& m) {
    std::ostringstream s;
    char line[256];
    std::snprintf(line, sizeof line,
                  "%zu reports, %zu jobs: %d done, %d skipped, %d failed, %d not run; %.2f s of "
                  "jobs, slowest shard %.2f s\n",
                  m.reports.size(), m.jobs.size(), m.done, m.skipped, m.failed, m.notRun,
                  m.jobSeconds, m.longestShard);
    s << line;
    for (const JobResult& r : m.jobs)
        if (r.status == JobStatus::Failed)
            s << "failed    job " << r.manifestIndex << ": " << r.input << ": " << r.error << "\n";
    for (int k : m.missingShards)
        s << "missing   shard " << k << "/" << m.shardCount << ": no report\n";
    for (const std::string& k : m.ranTwice) s << "ran twice " << k << "\n";
    return s.str();
}

}  // namespace envmap
