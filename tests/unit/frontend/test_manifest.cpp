// Batch manifests (manifest.h): validation with messages that name the manifest, the job
// and the field; defaults, per-job overrides, globs and templates, as the jobs carry them.
#include <envmap/analysis/environment.h>
#include <envmap/core/error.h>
#include <envmap/frontend/manifest.h>
#include <envmap/io/detect.h>
#include <envmap/io/image_io.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

using namespace envmap;
namespace fs = std::filesystem;

namespace {

struct Scratch {
    fs::path dir;
    Scratch() {
        dir = fs::temp_directory_path() / ("envmap_manifest_" + std::to_string(getpid()));
        fs::remove_all(dir);
        fs::create_directories(dir / "in");
    }
    ~Scratch() { fs::remove_all(dir); }
    std::string operator/(const std::string& n) const { return (dir / n).string(); }
};

void writeMap(const std::string& path, LayoutKind k, int size) {
    const LayoutSpec spec = LayoutSpec::withSize(k, size);
    Image img = rasterize(proceduralSky(), *makeLayout(spec), 1);
    tagLayout(img, spec);
    WriteOptions wo;
    wo.overwrite = true;
    writeImage(path, img, wo);
}

void writeText(const std::string& path, const std::string& text) {
    std::ofstream(path) << text;
}

std::string loadError(const std::string& manifest) {
    try {
        loadManifest(manifest);
    } catch (const Error& e) {
        EXPECT_EQ(e.kind(), ErrorKind::Usage) << e.what();
        return e.what();
    }
    return "";
}

}  // namespace

TEST(Manifest, ErrorsNameTheManifestTheJobAndTheField) {
    Scratch s;
    writeMap(s / "in/a.exr", LayoutKind::LatLong, 8);
    const std::string in = s / "in/a.exr", m = s / "m.json";
    struct Case {
        std::string jobs, expect;
    } cases[] = {
        {R"({"input": ")" + in + R"(", "output": "x.exr", "to": "cube", "sizee": 3})",
         "job 0: sizee: unknown field; did you mean 'size'?"},
        {R"({"input": ")" + in + R"(", "output": "x.exr", "to": "cube", "sise": 3})",
         "job 0: sise: unknown field; did you mean 'size'?"},
        {R"({"input": ")" + in + R"(", "output": "x.exr", "to": "cube", "zzz": 3})",
         "job 0: zzz: unknown field (fields: "},
        {R"({"input": ")" + in + R"(", "output": "x.exr", "to": "cube", "size": 0})",
         "job 0: size: 0: must be positive"},
        {R"({"input": ")" + in + R"(", "output": "x.exr", "to": "latlong", "width": -2})",
         "job 0: width: -2: must be positive"},
        {R"({"input": ")" + in + R"(", "output": "x.exr", "to": "cube", "size": "big"})",
         "job 0: size: must be an integer"},
        {R"({"input": ")" + in + R"(", "output": "x.exr", "to": "hexagon"})",
         "job 0: to: unknown layout 'hexagon'"},
        {R"({"input": ")" + s / "in/*.hdr" + R"(", "output": "x.exr", "to": "cube"})",
         "job 0: input: '"},
        {R"({"input": ")" + in + R"(", "output": "x_{size}.exr", "to": "cube"})",
         "job 0: output: uses {size}"},
        {R"({"input": ")" + in + R"(", "output": "x_{face}.exr", "to": "latlong"})",
         "job 0: output: unknown or misplaced {face}"},
        {R"({"input": ")" + in + R"(", "output": "x.exr"})", "job 0: to: missing"},
        {R"({"input": ")" + in + R"(", "output": "x.exr", "to": "cube", "filter": "sinc"})",
         "job 0: filter: unknown value 'sinc'"},
        {R"({"input": ")" + in + R"(", "output": "x.exr", "to": "cube"},
            {"input": ")" +
             in + R"(", "output": "x.exr", "to": "angular"})",
         "job 1: output: "},
        {R"({"input": ")" + s / "in/none.exr" + R"(", "output": "x.exr", "to": "cube"})",
         "job 0: input: "},
    };
    for (const Case& c : cases) {
        writeText(m, R"({"defaults": {}, "jobs": [)" + c.jobs + "]}");
        const std::string e = loadError(m);
        EXPECT_NE(e.find(c.expect), std::string::npos) << "got: " << e << "\nwanted: " << c.expect;
        EXPECT_EQ(e.rfind(m, 0), 0u) << e;  // the message starts with the manifest's path
    }
    writeText(m, R"({"defaults": {"size": -1, "rotate": 5}, "jobs": [{}]})");
    EXPECT_NE(loadError(m).find("defaults: rotate: must be"), std::string::npos) << loadError(m);
    writeText(m, "{\"jobs\": [");
    EXPECT_NE(loadError(m).find("not valid JSON"), std::string::npos);
}

TEST(Manifest, DefaultsJobsGlobsAndTemplatesBecomeJobs) {
    Scratch s;
    writeMap(s / "in/b.exr", LayoutKind::LatLong, 8);
    writeMap(s / "in/a.exr", LayoutKind::LatLong, 8);
    writeText(s / "m.json", R"({"defaults": {"to": "cube", "size": 16, "filter": "fast"},
      "jobs": [{"input": ")" + s / "in/*.exr" +
                                R"(", "output": ")" + s / "out_{stem}_{layout}_{size}.exr" + R"("},
               {"input": ")" + s / "in/a.exr" +
                                R"(", "output": ")" + s / "a_{face}.exr" +
                                R"(", "arrangement": "faces", "size": 8, "exposure": 1}]})");
    const std::vector<BatchJob> jobs = loadManifest(s / "m.json");
    ASSERT_EQ(jobs.size(), 3u);
    // The glob's files in name order, each with the defaults.
    EXPECT_EQ(jobs[0].input, s / "in/a.exr");
    EXPECT_EQ(jobs[0].output, s / "out_a_cube_16.exr");
    EXPECT_EQ(jobs[1].output, s / "out_b_cube_16.exr");
    EXPECT_EQ(jobs[0].manifestIndex, 0);
    EXPECT_EQ(jobs[0].convert.size, 16);
    EXPECT_EQ(jobs[0].convert.resample.filter, Filter::Fast);
    // The second job overrides size and names six faces.
    EXPECT_EQ(jobs[2].manifestIndex, 1);
    EXPECT_EQ(jobs[2].convert.size, 8);
    EXPECT_EQ(jobs[2].convert.exposure, 1.0);
    EXPECT_EQ(jobs[2].outputs.size(), 6u);
    // Different options, different hashes; the same options, the same hash.
    EXPECT_NE(jobs[0].optionsHash, jobs[2].optionsHash);
    EXPECT_EQ(loadManifest(s / "m.json")[0].optionsHash, jobs[0].optionsHash);
}

TEST(Manifest, RefusesDuplicateKeysDeepNestingAndEmptyPaths) {
    Scratch s;
    writeMap(s / "in/a.exr", LayoutKind::LatLong, 8);
    const std::string in = s / "in/a.exr", m = s / "m.json";
    writeText(m, R"({"jobs": [{"input": ")" + in +
                     R"(", "output": "x.exr", "to": "cube", "size": 8, "size": 16}]})");
    EXPECT_NE(loadError(m).find("size"), std::string::npos) << loadError(m);
    writeText(m, R"({"jobs": [{"input": "", "output": "x.exr", "to": "cube"}]})");
    EXPECT_NE(loadError(m).find("job 0: input"), std::string::npos) << loadError(m);
    std::string deep =
        R"({"jobs": [{"input": ")" + in + R"(", "output": "x.exr", "to": "cube", "x": )";
    for (int k = 0; k < 40; ++k) deep += "[";
    for (int k = 0; k < 40; ++k) deep += "]";
    writeText(m, deep + "}]}");
    EXPECT_NE(loadError(m), "");
    writeText(m, R"({"jobs": [{"input": ")" + in +
                     R"(", "output": "x.exr", "to": "cube", "threads": 5000}]})");
    EXPECT_NE(loadError(m).find("threads"), std::string::npos) << loadError(m);
}
