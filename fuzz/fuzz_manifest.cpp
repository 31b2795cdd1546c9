// libFuzzer target: bytes -> a batch manifest -> loadManifest -> a dry run of runBatch.
// Every input must end in success or in envmap::Error: no crash, no hang, no sanitizer
// report, and an error message is one printable line of at most 1000 bytes (+ "...").
// Build: see fuzz/README.md.
#include <envmap/core/error.h>
#include <envmap/frontend/manifest.h>
#include <envmap/tasks/batch.h>
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

namespace {

const std::string& workDir() {
    static const std::string dir = [] {
        const char* t = std::getenv("TMPDIR");
        std::string d = std::string(t && *t ? t : "/tmp") + "/envmap-fuzz-manifest-" +
                        std::to_string(::getpid());
        std::filesystem::create_directories(d);
        return d;
    }();
    return dir;
}

void checkMessage(const envmap::Error& e) {
    const std::string m = e.what();
    if (m.size() > 1003) std::abort();
    for (unsigned char c : m)
        if (c < 0x20 || c == 0x7f) std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    // Jobs name files relative to the manifest's folder: run from there.
    static const bool inDir = ::chdir(workDir().c_str()) == 0;
    if (!inDir) return 0;
    const std::string path = "m.json";
    FILE* f = std::fopen(path.c_str(), "wb");
    if (!f) return 0;
    std::fwrite(data, 1, size, f);
    std::fclose(f);
    try {
        const std::vector<envmap::BatchJob> jobs = envmap::loadManifest(path);
        envmap::BatchOptions o;
        o.dryRun = true;
        o.inputs = envmap::batchInputs(jobs, {path});
        envmap::runBatch(jobs, o);
    } catch (const envmap::Error& e) {
        checkMessage(e);
    }
    return 0;
}
