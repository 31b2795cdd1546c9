// batch.h: incremental runs, failure isolation and sharding, on many
// small generated maps covering every layout and option.
#include <envmap/analysis/environment.h>
#include <envmap/core/error.h>
#include <envmap/frontend/manifest.h>
#include <envmap/io/face_patterns.h>
#include <envmap/io/image_io.h>
#include <envmap/tasks/batch.h>
#include <gtest/gtest.h>

#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <set>
#include <thread>

#include "test_support.h"

using namespace envmap;
namespace fs = std::filesystem;

namespace {

struct Scratch {
    fs::path dir;
    Scratch() {
        dir = fs::temp_directory_path() /
              ("envmap_batch_" + std::to_string(getpid()) + "_" + std::to_string(counter()++));
        fs::remove_all(dir);
        fs::create_directories(dir / "in");
        fs::create_directories(dir / "out");
    }
    ~Scratch() { fs::remove_all(dir); }
    std::string operator/(const std::string& n) const { return (dir / n).string(); }
    static int& counter() {
        static int c = 0;
        return c;
    }
};

void writeMap(const std::string& path, LayoutKind k, int size,
              CubeArrangement a = CubeArrangement::HCross) {
    const LayoutSpec spec = LayoutSpec::withSize(k, size, Convention::GL, a);
    auto L = makeLayout(spec);
    Image img = rasterize(proceduralSky(), *L, 1);
    tagLayout(img, spec);
    WriteOptions wo;
    wo.type = PixelType::Float;
    wo.overwrite = true;
    writeImage(path, img, wo);
}

void writeText(const std::string& path, const std::string& text) {
    std::ofstream(path) << text;
}

// A manifest over every target layout and the options of the to-X subcommands.
std::string bigManifest(const Scratch& s) {
    return R"({
  "defaults": {"size": 24, "format": "float"},
  "jobs": [
    {"input": ")" +
           s / "in/ll*.exr" + R"(", "output": ")" + s / "out/{stem}_{layout}_{size}.exr" + R"(",
     "to": "cube", "arrangement": "vcross"},
    {"input": ")" +
           s / "in/ll0.exr" + R"(", "output": ")" + s / "out/{stem}_exrcube.exr" + R"(",
     "to": "cube", "convention": "openexr", "compression": "piz"},
    {"input": ")" +
           s / "in/probe.exr" + R"(", "output": ")" + s / "out/probe_{face}.exr" + R"(",
     "to": "cube", "arrangement": "faces", "from": "angular", "exposure": 1.5},
    {"input": ")" +
           s / "in/cross.exr" + R"(", "output": ")" + s / "out/{stem}_ll.exr" + R"(",
     "to": "latlong", "width": 64, "rotate": "90,0,0", "filter": "gaussian"},
    {"input": ")" +
           s / "in/ll1.exr" + R"(", "output": ")" + s / "out/{stem}_zup.exr" + R"(",
     "to": "latlong", "convention": "zup", "flip": true, "format": "half"},
    {"input": ")" +
           s / "in/ll1.exr" + R"(", "output": ")" + s / "out/{stem}_angular.exr" + R"(",
     "to": "angular", "filter": "bilinear", "nan": "zero"},
    {"input": ")" +
           s / "in/ll2.exr" + R"(", "output": ")" + s / "out/{stem}_mb.tif" + R"(",
     "to": "mirrorball", "filter": "nearest", "rotate": [10, 20, 30]},
    {"input": ")" +
           s / "in/ll2.exr" + R"(", "output": ")" + s / "out/{stem}_{half}.exr" + R"(",
     "to": "paraboloid"},
    {"input": ")" +
           s / "in/ll3.exr" + R"(", "output": ")" + s / "out/{stem}_oct.exr" + R"(",
     "to": "octahedral", "threads": 1},
    {"input": ")" +
           s / "in/ll3.exr" + R"(", "output": ")" + s / "out/{stem}_eao.exr" + R"(",
     "to": "octahedral", "equal-area": true, "max-memory": "512M"},
    {"input": ")" +
           s / "in/oct.exr" + R"(", "output": ")" + s / "out/{stem}_png.png" + R"(",
     "to": "latlong", "from": "octahedral", "format": "uint8"}
  ]})";
}

void makeInputs(const Scratch& s) {
    for (int k = 0; k < 4; ++k)
        writeMap(s / ("in/ll" + std::to_string(k) + ".exr"), LayoutKind::LatLong, 16);
    writeMap(s / "in/probe.exr", LayoutKind::Angular, 32);
    writeMap(s / "in/cross.exr", LayoutKind::Cube, 12);
    writeMap(s / "in/oct.exr", LayoutKind::Octahedral, 32);
}

}  // namespace

TEST(Batch, EveryLayoutAndOptionMatchesTheSingleSubcommand) {
    Scratch s;
    makeInputs(s);
    writeText(s / "m.json", bigManifest(s));
    const std::vector<BatchJob> jobs = loadManifest(s / "m.json");
    ASSERT_EQ(jobs.size(), 14u);  // 4 lat-longs by glob + 10 single jobs
    BatchOptions o;
    o.jobs = 2;
    const BatchResult r = runBatch(jobs, o);
    ASSERT_EQ(r.failed, 0) << toJson(r);
    EXPECT_EQ(r.done, 14);
    // Each output is what the same options give through convertFile (the to-X command).
    for (const BatchJob& j : jobs) {
        ConvertOptions c = j.convert;
        c.output = s / ("out/ref_" + fs::path(j.output).filename().string());
        c.metadata.clear();
        convertFile(c);
        std::vector<std::string> refs = {c.output};
        if (isFacePattern(c.output)) {
            refs.clear();
            for (int f = 0; f < 6; ++f)
                refs.push_back(expandPattern(c.output, "face", faceFileName(f)));
        }
        if (isHalfPattern(c.output))
            refs = {expandPattern(c.output, "half", "front"),
                    expandPattern(c.output, "half", "back")};
        ASSERT_EQ(refs.size(), j.outputs.size());
        for (size_t k = 0; k < refs.size(); ++k) {
            const Image a = readImage(j.outputs[k]), b = readImage(refs[k]);
            ASSERT_EQ(a.pixels.size(), b.pixels.size()) << j.outputs[k];
            EXPECT_EQ(0, std::memcmp(a.pixels.data(), b.pixels.data(), a.bytes())) << j.outputs[k];
            if (fs::path(j.outputs[k]).extension() == ".exr") {
                EXPECT_EQ(readAttribute(j.outputs[k], "envmap:batch_options_hash"), j.optionsHash);
            }
        }
    }
}

TEST(Batch, RerunsSkipTouchedInputsAndChangedOptionsRerun) {
    Scratch s;
    for (int k = 0; k < 4; ++k)
        writeMap(s / ("in/ll" + std::to_string(k) + ".exr"), LayoutKind::LatLong, 16);
    auto manifest = [&](double exposure) {
        writeText(s / "m.json", R"({"defaults": {"to": "cube", "size": 16}, "jobs": [
            {"input": ")" + s / "in/ll*.exr" +
                                    R"(", "output": ")" + s / "out/{stem}.exr" + R"("},
            {"input": ")" + s / "in/ll0.exr" +
                                    R"(", "output": ")" + s / "out/bright.exr" + R"(",
             "exposure": )" + std::to_string(exposure) +
                                    "}]}");
        return loadManifest(s / "m.json");
    };
    BatchOptions o;
    BatchResult r = runBatch(manifest(1), o);
    ASSERT_EQ(r.done, 5);
    r = runBatch(manifest(1), o);
    EXPECT_EQ(r.skipped, 5);
    EXPECT_EQ(r.done, 0);
    // Touching one input reruns only its job; the other job of that input is also stale.
    fs::last_write_time(s / "in/ll2.exr", fs::file_time_type::clock::now());
    r = runBatch(manifest(1), o);
    EXPECT_EQ(r.done, 1);
    for (const JobResult& j : r.jobs)
        EXPECT_EQ(j.status == JobStatus::Done, j.input == s / "in/ll2.exr") << j.input;
    // Changing a job's options reruns that job only.
    r = runBatch(manifest(2), o);
    ASSERT_EQ(r.done, 1);
    for (const JobResult& j : r.jobs)
        if (j.status == JobStatus::Done) {
            EXPECT_EQ(j.reason, "options changed");
        }
    // --force redoes everything; --dry-run decides without running.
    o.dryRun = true;
    o.force = true;
    r = runBatch(manifest(2), o);
    EXPECT_EQ(r.notRun, 5);
    EXPECT_EQ(r.done, 0);
}

TEST(Batch, ACorruptInputFailsOnlyItsJob) {
    Scratch s;
    for (int k = 0; k < 3; ++k)
        writeMap(s / ("in/ll" + std::to_string(k) + ".exr"), LayoutKind::LatLong, 16);
    // Truncate one input to half its bytes.
    const std::string bad = s / "in/ll1.exr";
    const auto size = fs::file_size(bad);
    fs::resize_file(bad, size / 2);
    writeText(s / "m.json", R"({"jobs": [{"input": ")" + s / "in/ll*.exr" + R"(", "output": ")" +
                                s / "out/{stem}.exr" + R"(", "to": "angular", "size": 16}]})");
    BatchOptions o;
    o.jobs = 2;
    const BatchResult r = runBatch(loadManifest(s / "m.json"), o);
    EXPECT_EQ(r.failed, 1);
    EXPECT_EQ(r.done, 2);
    for (const JobResult& j : r.jobs) {
        if (j.input == bad) {
            EXPECT_EQ(j.status, JobStatus::Failed);
            EXPECT_NE(j.error.find(bad), std::string::npos) << j.error;
        }
    }
    EXPECT_FALSE(fs::exists(s / "out/ll1.exr"));
    // --fail-fast: after the failure no new job starts (one worker, in order).
    o.jobs = 1;
    o.failFast = true;
    o.force = true;
    const BatchResult f = runBatch(loadManifest(s / "m.json"), o);
    EXPECT_EQ(f.failed, 1);
    EXPECT_EQ(f.notRun, 1);  // ll2 after ll1
}

TEST(Batch, ShardsCoverTheManifestExactlyOnce) {
    Scratch s;
    for (int k = 0; k < 4; ++k)
        writeMap(s / ("in/ll" + std::to_string(k) + ".exr"), LayoutKind::LatLong, 8);
    std::string jobs;
    for (int k = 0; k < 40; ++k)
        jobs += std::string(k ? "," : "") + R"({"input": ")" +
                s / ("in/ll" + std::to_string(k % 4) + ".exr") + R"(", "output": ")" +
                s / ("out/j" + std::to_string(k) + ".exr") + R"("})";
    writeText(s / "m.json", R"({"defaults": {"to": "cube", "size": 8}, "jobs": [)" + jobs + "]}");
    const auto all = loadManifest(s / "m.json");
    for (int n : {1, 3, 7}) {
        std::multiset<std::string> seen;
        for (int k = 0; k < n; ++k) {
            BatchOptions o;
            o.dryRun = true;
            o.shardIndex = k;
            o.shardCount = n;
            for (const JobResult& j : runBatch(all, o).jobs) seen.insert(j.outputs[0]);
        }
        EXPECT_EQ(seen.size(), all.size()) << n << " shards";
        for (const BatchJob& j : all) EXPECT_EQ(seen.count(j.outputs[0]), 1u) << j.output;
    }
    BatchOptions bad;
    bad.shardIndex = 3;
    bad.shardCount = 3;
    EXPECT_THROW(runBatch(all, bad), Error);
}
