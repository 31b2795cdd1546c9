#include "cli.h"

#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cstdio>

namespace envmap::cli {

TemporaryFiles& temporaries() {
    static TemporaryFiles files;
    return files;
}

namespace {
extern "C" void removeTemporariesAndDie(int sig) {
    temporaries().removeAll();
    ::signal(sig, SIG_DFL);
    ::raise(sig);  // the conventional 128 + signal status
}
}  // namespace

void installSignalCleanup() {
    temporaries();  // constructed before any handler can run
    struct sigaction sa {};
    sa.sa_handler = removeTemporariesAndDie;
    sigemptyset(&sa.sa_mask);
    // Every signal whose default action ends the process and that a terminal, a scheduler
    // or a closed pipe sends; SIGKILL cannot be caught (removeStaleTemporaries).
    for (int sig : {SIGINT, SIGTERM, SIGHUP, SIGQUIT, SIGPIPE, SIGXCPU, SIGUSR1, SIGUSR2})
        sigaction(sig, &sa, nullptr);
    // Over RLIMIT_FSIZE a write fails with EFBIG, which the write path reports like a full
    // disk, instead of the signal ending the process.
    ::signal(SIGXFSZ, SIG_IGN);
}

namespace {
// The bar on the terminal, if any: a notice ends its line first, so that the two do not
// share one (the CLI's own state; the library has none).
std::atomic<Progress*> shownBar{nullptr};
}  // namespace

void attach(WriteOptions& write, bool quiet) {
    write.temporaries = &temporaries();
    if (quiet) return;
    write.notice = [](const std::string& n) {
        if (Progress* bar = shownBar.load()) bar->breakLine();
        std::fprintf(stderr, "envmap: %s\n", printableLine(n).c_str());
    };
}

CLI::Validator positive() {
    return CLI::Validator(
        [](std::string& s) -> std::string {
            try {
                size_t used = 0;
                if (std::stoll(s, &used) >= 1 && used == s.size()) return "";
            } catch (const std::exception&) {
            }
            return "must be a positive whole number, got '" + s + "'";
        },
        "N");
}

int exitCode(ErrorKind kind) {
    switch (kind) {
        case ErrorKind::Usage:
            return 2;
        case ErrorKind::Input:
            return 1;
        case ErrorKind::Output:
            return 4;
    }
    return 1;
}

nlohmann::ordered_json sourceJson(const std::string& input, const Detection& source) {
    nlohmann::ordered_json j;
    j["input"] = input;
    j["from"] = source.spec.describe();
    j["detected_by"] = source.reason;
    return j;
}

void addExamples(CLI::App* c, const std::vector<Example>& examples) {
    std::string text = "Examples:";
    for (const Example& e : examples) text += std::string("\n  ") + e.command + "\n      " + e.does;
    c->footer(text);
}

void addPrintingFlags(CLI::App* c, Printing& p, const std::string& verboseHelp) {
    c->add_flag("-v,--verbose", p.verbose, verboseHelp);
    c->add_flag("-q,--quiet", p.quiet, "print nothing but errors");
    c->add_flag("--json", p.json, "print the report as JSON on stdout");
}

void addFileOptions(CLI::App* c, FileArgs& a, const FileOptionsHelp& h) {
    c->add_option("INPUT", a.input, h.input)->required();
    if (h.outputRequired)
        c->add_option("OUTPUT", a.output, h.output)->required();
    else
        c->add_option("-o,--output", a.output, h.output);
    c->add_option("--from", a.from,
                  "input layout, overriding detection: " + joinNames(layoutNames()));
    c->add_option(
        "--from-convention", a.fromConvention,
        "input convention: " + joinNames(conventionNames()) + " (default: detected, else gl)");
    c->add_option("--from-arrangement", a.fromArrangement,
                  "input cube arrangement (default: from the aspect ratio)");
    c->add_option("--rotate", a.rotate, "rotate the environment: yaw,pitch,roll in degrees");
    c->add_flag("--flip", a.flip, "mirror the environment (inside/outside view)");
    c->add_option("--exposure", a.exposure, "exposure change in stops");
    c->add_option(
        "--filter", a.filter,
        "area (default: the exact box over each texel, constants kept at rims), exact (the "
        "same box, flux kept at rims), fast (its mip-map approximation: measured 1.3x faster "
        "for a 4096 lat-long to 1304-px faces, 2.3x for a lat-long to its own size), gaussian, "
        "bilinear, nearest");
    c->add_option("--threads", a.threads, "worker threads (default: all cores)")
        ->check(CLI::Range(0, kMaxThreads));
    c->add_option("--format", a.format,
                  "output pixel type: auto, half, float, uint8, uint16; for .ktx2 / .dds: "
                  "auto, rgba16f (half), rgba32f (float), b10g11r11, e5b9g9r9");
    c->add_option("--compression", a.compression,
                  "EXR compression: none, zip, zips, piz, rle, pxr24, b44, dwaa, dwab");
    c->add_option("--tonemap", a.toneMap, h.toneMap);
    const std::string others = h.nanDefault == "keep" ? "zero, neighbors" : "keep, neighbors";
    c->add_option("--nan", a.nan,
                  "non-finite input texels: " + h.nanDefault + " (default), " + others);
    c->add_option("--colorspace-in", a.colourIn,
                  "input colour space (OpenColorIO), converted to scene_linear");
    c->add_option("--colorspace-out", a.colourOut,
                  "output colour space (OpenColorIO), from scene_linear");
    c->add_option("--ocio-config", a.ocioConfig, "OpenColorIO config file (default: $OCIO)");
    c->add_option("--max-memory", a.maxMemory,
                  "memory budget for one image, e.g. 2G (default: half the RAM)");
    c->add_flag("--force", a.force, "replace an existing output");
}

Progress::Progress(bool enabled, const char* what)
    : enabled_(enabled && isatty(2)), what_(what), start_(std::chrono::steady_clock::now()) {
    if (enabled_) shownBar = this;
}

void Progress::breakLine() {
    std::lock_guard<std::mutex> lock(m_);
    if (shown_ && !done_) {
        std::fprintf(stderr, "\n");
        shown_ = false;
        last_ = 0;  // drawn again on the next line at the next update
    }
}

void Progress::operator()(const char* step, double f) {
    if (!enabled_) return;
    std::lock_guard<std::mutex> lock(m_);
    if (step_ != step) {
        if (shown_ && !done_) std::fprintf(stderr, "\n");
        step_ = step;
        shown_ = done_ = false;
        last_ = 0;
    }
    if (done_) return;
    const double t =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    if (t < 1.0 || (f < 1.0 && t - last_ < 0.1)) return;
    last_ = t;
    f = std::clamp(f, 0.0, 1.0);
    const int w = 30, n = static_cast<int>(f * w);
    std::fprintf(stderr, "\r  %-12s [%s%s] %3d%%", step, std::string(n, '#').c_str(),
                 std::string(w - n, ' ').c_str(), static_cast<int>(f * 100));
    shown_ = true;
    // The finished bar ends its line at once: what the command prints next starts its own.
    if (f >= 1.0) std::fprintf(stderr, "\n"), done_ = true;
}

Progress::~Progress() {
    Progress* self = this;
    shownBar.compare_exchange_strong(self, nullptr);
    if (shown_ && !done_) std::fprintf(stderr, "\n");
}

}  // namespace envmap::cli
