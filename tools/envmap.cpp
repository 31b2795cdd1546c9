// envmap command line: parses options, calls one library function per subcommand, prints.
#include <envmap/analysis.h>
#include <envmap/batch.h>
#include <envmap/compare.h>
#include <envmap/convert.h>
#include <envmap/convert_args.h>
#include <envmap/error.h>
#include <envmap/generate.h>
#include <envmap/info.h>
#include <envmap/render_args.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <iostream>
#include <mutex>
#include <nlohmann/json.hpp>
#include <sstream>

using namespace envmap;

namespace {

// Exit codes, the CLI's contract (README "Files and failures"): 1 a file could not be read
// or written, 2 the request itself is wrong; 3 is compare's --fail-above.
int exitCode(ErrorKind kind) {
    switch (kind) {
        case ErrorKind::Usage:
            return 2;
        case ErrorKind::Input:
        case ErrorKind::Output:
            return 1;
    }
    return 1;
}

// A progress bar on stderr, only on a terminal and only once the work has run a second.
class Progress {
  public:
    explicit Progress(bool enabled, const char* what = "resampling")
        : enabled_(enabled && isatty(2)), what_(what), start_(std::chrono::steady_clock::now()) {}
    void operator()(double f) {
        if (!enabled_) return;
        std::lock_guard<std::mutex> lock(m_);
        const double t =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
        if (t < 1.0 || (f < 1.0 && t - last_ < 0.1)) return;
        last_ = t;
        const int w = 30, n = static_cast<int>(f * w);
        std::fprintf(stderr, "\r  %s [%s%s] %3d%%", what_, std::string(n, '#').c_str(),
                     std::string(w - n, ' ').c_str(), static_cast<int>(f * 100));
        shown_ = true;
    }
    ~Progress() {
        if (shown_) std::fprintf(stderr, "\n");
    }

  private:
    bool enabled_, shown_ = false;
    const char* what_;
    double last_ = 0;
    std::mutex m_;
    std::chrono::steady_clock::time_point start_;
};

// The to-X options: the library's ConvertArgs plus what only the command line prints.
struct CliConvertArgs : ConvertArgs {
    bool verbose = false, quiet = false, json = false;
};

void addConvertOptions(CLI::App* c, CliConvertArgs& a, bool cube, bool latlong, bool octa) {
    c->add_option(
         "INPUT", a.input,
         "input map (or a pattern with {face} for six cube faces, {half} for paraboloid halves)")
        ->required();
    c->add_option(
         "OUTPUT", a.output,
         "output file (the format follows the extension; {face} / {half} patterns allowed)")
        ->required();
    c->add_option("--from", a.from,
                  "input layout, overriding detection: " + joinNames(layoutNames()));
    c->add_option(
        "--from-convention", a.fromConvention,
        "input convention: " + joinNames(conventionNames()) + " (default: detected, else gl)");
    c->add_option("--from-arrangement", a.fromArrangement,
                  "input cube arrangement (default: from the aspect ratio)");
    c->add_option("--size", a.size,
                  latlong ? "output height (width = 2 x size)"
                          : "output face / disc / square / hemisphere side (default: keep the "
                            "source's angular resolution)");
    if (latlong) c->add_option("--width", a.width, "output width (height = width / 2)");
    if (cube)
        c->add_option("--arrangement", a.arrangement,
                      "hcross, vcross, hstrip, vstrip, 3x2, exr (OpenEXR N x 6N), or faces (use "
                      "{face} in OUTPUT)");
    if (octa)
        c->add_flag("--equal-area", a.equalArea,
                    "equal-area octahedral (Clarberg; pbrt-v4's layout)");
    c->add_option(
        "--convention", a.convention,
        "output convention (tool preset): " + joinNames(conventionNames()) + " (default gl)");
    c->add_option("--rotate", a.rotate, "rotate the environment: yaw,pitch,roll in degrees");
    c->add_flag("--flip", a.flip, "mirror the environment (inside/outside view)");
    c->add_option("--exposure", a.exposure, "exposure change in stops");
    c->add_option("--filter", a.filter, "area (default), gaussian, bilinear, nearest");
    c->add_option("--threads", a.threads, "worker threads (default: all cores)");
    c->add_option("--format", a.format, "output pixel type: auto, half, float, uint8, uint16");
    c->add_option("--compression", a.compression,
                  "EXR compression: none, zip, zips, piz, rle, pxr24, b44, dwaa, dwab");
    c->add_option("--tonemap", a.toneMap,
                  "8/16-bit outputs: none (default: clip at 1), clamp, reinhard, filmic");
    c->add_option("--nan", a.nan, "non-finite input texels: keep (default), zero, neighbors");
    c->add_option("--colorspace-in", a.colourIn,
                  "input colour space (OpenColorIO), converted to scene_linear");
    c->add_option("--colorspace-out", a.colourOut,
                  "output colour space (OpenColorIO), from scene_linear");
    c->add_option("--ocio-config", a.ocioConfig, "OpenColorIO config file (default: $OCIO)");
    c->add_option("--max-memory", a.maxMemory,
                  "memory budget for one image, e.g. 2G (default: half the RAM)");
    c->add_flag("--force", a.force, "replace an existing output");
    c->add_flag("-v,--verbose", a.verbose, "print the layouts, flux difference and timings");
    c->add_flag("-q,--quiet", a.quiet, "print nothing but errors");
    c->add_flag("--json", a.json, "print the report as JSON on stdout");
}

int runConvert(LayoutKind to, const CliConvertArgs& a) {
    ConvertOptions o = toConvertOptions(to, a);
    Progress progress(!a.quiet && !a.json);
    o.resample.progress = [&progress](double f) { progress(f); };

    const ConvertReport r = convertFile(o);
    if (a.json) {
        nlohmann::ordered_json j;
        j["input"] = a.input;
        j["from"] = r.source.spec.describe();
        j["detected_by"] = r.source.reason;
        j["to"] = r.target.describe();
        j["outputs"] = r.outputs;
        j["output_type"] = pixelTypeName(r.outputType);
        j["flux_in"] = r.fluxIn;
        j["flux_out"] = r.fluxOut;
        j["relative_flux_difference"] = r.relativeFluxDifference;
        j["non_finite_texels"] = r.nonFinite;
        j["seconds"] = {
            {"read", r.secondsRead}, {"resample", r.secondsResample}, {"write", r.secondsWrite}};
        std::cout << j.dump(2) << "\n";
        return 0;
    }
    if (a.quiet) return 0;
    if (r.nonFinite > 0)
        std::cerr << "envmap: warning: " << a.input << ": " << r.nonFinite
                  << " texels with NaN/Inf ("
                  << (a.nan == "keep" ? "kept; --nan zero or --nan neighbors replaces them"
                                      : "replaced")
                  << ")\n";
    if (a.verbose) {
        std::printf("%s: %s [%s]\n", a.input.c_str(), r.source.spec.describe().c_str(),
                    r.source.reason.c_str());
        std::printf("  -> %s, %s\n", r.target.describe().c_str(), pixelTypeName(r.outputType));
        std::printf("  flux difference %.3e (relative, worst channel)\n", r.relativeFluxDifference);
        std::printf("  read %.3f s, resample %.3f s, write %.3f s\n", r.secondsRead,
                    r.secondsResample, r.secondsWrite);
    }
    for (const auto& out : r.outputs) std::printf("%s\n", out.c_str());
    return 0;
}

// render and to-perspective: the library's RenderArgs plus what only the command line prints.
struct CliRenderArgs : RenderArgs {
    bool verbose = false, quiet = false, json = false;
};

void addRenderOptions(CLI::App* c, CliRenderArgs& a, bool perspective) {
    c->add_option("INPUT", a.input, "environment map, any layout")->required();
    c->add_option("OUTPUT", a.output, "image: .png/.jpg (tone-mapped, sRGB) or .exr/.hdr/.tif")
        ->required();
    c->add_option("--from", a.from,
                  "input layout, overriding detection: " + joinNames(layoutNames()));
    c->add_option("--from-convention", a.fromConvention,
                  "input convention: " + joinNames(conventionNames()));
    c->add_option("--from-arrangement", a.fromArrangement, "input cube arrangement");
    if (perspective) {
        c->add_option("--yaw", a.yaw,
                      "view direction: degrees about +Y (0 looks along -Z, 90 "
                      "toward -X, 180 at the lat-long centre +Z)");
        c->add_option("--pitch", a.pitch, "degrees up from the horizon");
        c->add_option("--roll", a.roll, "degrees about the view direction");
        c->add_option("--fov", a.fov, "horizontal field of view in degrees (default 90)");
    } else {
        c->add_option("--object", a.object, "sphere (default), torus, cube, none");
        c->add_option("--mesh", a.mesh, "a triangle mesh (OBJ), fitted into the unit sphere");
        c->add_option("--mirror-plane", a.mirrorPlane,
                      "a planar mirror a,b,c,d: the plane a x + b y + c z + d = 0");
        c->add_flag("--mirror-floor", a.mirrorFloor, "a mirror floor under the object (y = -1)");
        c->add_option("--eye", a.eye, "camera position x,y,z (default 0,1,4)");
        c->add_option("--target", a.target, "point looked at (default 0,0,0)");
        c->add_option("--up", a.up, "camera up vector (default 0,1,0)");
        c->add_option("--fov", a.fov, "horizontal field of view in degrees (default 40)");
        c->add_option("--samples", a.samples, "rays per pixel along each axis (default 3: 9 rays)");
        c->add_option("--bounces", a.bounces, "most mirror bounces per ray (default 8)");
        c->add_flag("--no-bg", a.noBackground,
                    "no environment behind the object: alpha 0 there (RGBA output)");
    }
    c->add_option("--size", a.size, "image size: N or WxH (default 512)");
    c->add_option("--rotate", a.rotate, "rotate the environment: yaw,pitch,roll in degrees");
    c->add_flag("--flip", a.flip, "mirror the environment");
    c->add_option("--exposure", a.exposure, "exposure change in stops");
    c->add_option("--tonemap", a.toneMap,
                  perspective ? "8/16-bit outputs: none (default), clamp, reinhard, filmic"
                              : "8/16-bit outputs: filmic (default), reinhard, clamp, none; "
                                "float outputs stay linear unless given");
    c->add_option("--filter", a.filter, "area (default), gaussian, bilinear, nearest");
    c->add_option("--threads", a.threads, "worker threads (default: all cores)");
    c->add_option("--format", a.format, "output pixel type: auto, half, float, uint8, uint16");
    c->add_option("--compression", a.compression, "EXR compression");
    c->add_option("--nan", a.nan, "non-finite input texels: zero (default), keep, neighbors");
    c->add_option("--colorspace-in", a.colourIn, "input colour space (OpenColorIO)");
    c->add_option("--colorspace-out", a.colourOut, "output colour space (OpenColorIO)");
    c->add_option("--ocio-config", a.ocioConfig, "OpenColorIO config file (default: $OCIO)");
    c->add_option("--max-memory", a.maxMemory, "memory budget for one image, e.g. 2G");
    c->add_flag("--force", a.force, "replace an existing output");
    c->add_flag("-v,--verbose", a.verbose, "print the input layout and timings");
    c->add_flag("-q,--quiet", a.quiet, "print nothing but errors");
    c->add_flag("--json", a.json, "print the report as JSON on stdout");
}

int runRender(const CliRenderArgs& a, bool perspective) {
    RenderOptions o = perspective ? toPerspectiveOptions(a) : toRenderOptions(a);
    Progress progress(!a.quiet && !a.json, "rendering");
    o.settings.progress = [&progress](double f) { progress(f); };
    const RenderReport r = renderFile(o);
    if (a.json) {
        nlohmann::ordered_json j;
        j["input"] = a.input;
        j["from"] = r.source.spec.describe();
        j["detected_by"] = r.source.reason;
        j["output"] = a.output;
        j["output_type"] = pixelTypeName(r.outputType);
        j["tonemap"] = toneMapName(r.toneMap);
        j["non_finite_texels"] = r.nonFinite;
        j["size"] = {o.camera.width, o.camera.height};
        j["seconds"] = {
            {"read", r.secondsRead}, {"render", r.secondsRender}, {"write", r.secondsWrite}};
        std::cout << j.dump(2) << "\n";
        return 0;
    }
    if (a.quiet) return 0;
    if (r.nonFinite > 0)
        std::cerr << "envmap: warning: " << a.input << ": " << r.nonFinite
                  << " texels with NaN/Inf (" << (a.nan == "keep" ? "kept" : "replaced") << ")\n";
    if (a.verbose) {
        std::printf("%s: %s [%s]\n", a.input.c_str(), r.source.spec.describe().c_str(),
                    r.source.reason.c_str());
        std::printf("  -> %dx%d %s, tone map %s\n", o.camera.width, o.camera.height,
                    pixelTypeName(r.outputType), toneMapName(r.toneMap));
        std::printf("  read %.3f s, render %.3f s, write %.3f s\n", r.secondsRead, r.secondsRender,
                    r.secondsWrite);
    }
    std::printf("%s\n", a.output.c_str());
    return 0;
}

struct AnalyzeArgs {
    std::string subject, convention, arrangement, from, fromConvention, fromArrangement, match,
        matchBy = "worst", quantity = "solid-angle", heatmap, heatmapSphere, report, layouts;
    int size = 0, width = 0, threads = 0, sphereWidth = 1024;
    long long texels = 6000000;
    bool json = false, force = false;
};

std::vector<LayoutKind> parseLayoutList(const std::string& list) {
    std::vector<LayoutKind> v;
    std::stringstream ss(list);
    std::string part;
    while (std::getline(ss, part, ','))
        v.push_back(parseOption<LayoutKind>("--layouts", part, parseLayoutName, layoutNames()));
    return v;
}

int runAnalyze(const AnalyzeArgs& a) {
    AnalyzeOptions o;
    o.subject = a.subject;
    o.size = a.width > 0 ? a.width / 2 : a.size;
    const PresetChoice preset = parsePreset(a.convention, a.arrangement);
    o.convention = preset.convention;
    o.arrangement = preset.arrangement;
    o.hints = parseLayoutHints(a.from, a.fromConvention, a.fromArrangement);
    if (!a.match.empty())
        o.match = parseOption<LayoutKind>("--match", a.match, parseLayoutName, layoutNames());
    o.matchBy = a.matchBy == "median" ? MatchCriterion::Median : MatchCriterion::Worst;
    if (a.matchBy != "median" && a.matchBy != "worst")
        throw Error(ErrorKind::Usage,
                    "--match-by: unknown value '" + a.matchBy + "' (one of: worst, median)");
    o.quantity = parseOption<Quantity>("--quantity", a.quantity, parseQuantity, quantityNames());
    o.heatmap = a.heatmap;
    o.heatmapSphere = a.heatmapSphere;
    if (a.sphereWidth < 2 || a.sphereWidth % 2)
        throw Error(ErrorKind::Usage, "--sphere-width must be even and positive");
    o.sphereWidth = a.sphereWidth;
    o.reportDir = a.report;
    if (!a.layouts.empty()) o.reportLayouts = parseLayoutList(a.layouts);
    o.reportTexels = a.texels;
    o.overwrite = a.force;
    o.threads = a.threads;
    const AnalyzeResult r = analyze(o);
    if (a.json) {
        nlohmann::ordered_json j;
        if (r.analysis) j = nlohmann::ordered_json::parse(toJson(*r.analysis));
        if (r.matched)
            j["match"] = {{"layout", layoutName(r.matched->kind)},
                          {"criterion", a.matchBy},
                          {"size", r.matched->size()},
                          {"width", r.matched->width},
                          {"height", r.matched->height}};
        if (!r.written.empty()) j["written"] = r.written;
        std::cout << j.dump(2) << "\n";
        return 0;
    }
    if (r.analysis) std::cout << toText(*r.analysis);
    if (r.matched)
        std::printf("  %-26s %s (size %d)\n", ("to match (" + a.matchBy + ")").c_str(),
                    r.matched->describe().c_str(), r.matched->size());
    for (const auto& f : r.written) std::printf("%s\n", f.c_str());
    return 0;
}

struct CompareArgs {
    std::string a, b, fromA, fromB, via, convention, arrangement, diff;
    int grid = 0, size = 0, diffWidth = 1024, threads = 0;
    double peak = 0, failAbove = -1;
    bool json = false, force = false;
};

// Exit 3 when --fail-above is exceeded: distinct from errors (1) and usage (2).
int printComparison(const Comparison& c, const CompareArgs& a) {
    std::cout << (a.json ? toJson(c) + "\n" : toText(c));
    if (!a.diff.empty() && !a.json) std::printf("%s\n", a.diff.c_str());
    if (a.failAbove >= 0 && !(c.worstRelRmse() <= a.failAbove)) {
        std::fprintf(stderr, "envmap: relative RMSE %.4e exceeds --fail-above %.4e\n",
                     c.worstRelRmse(), a.failAbove);
        return 3;
    }
    return 0;
}

void addCompareOptions(CLI::App* c, CompareArgs& a) {
    c->add_option("--grid", a.grid,
                  "side N of the N x N equal-area direction grid (default: twice the finer "
                  "map's texel count, at most 2048)");
    c->add_option("--peak", a.peak, "PSNR peak (default: the largest value of the first map)");
    c->add_option("--diff", a.diff, "write the difference (B - A) as a float lat-long EXR");
    c->add_option("--diff-width", a.diffWidth, "width of the --diff lat-long (default 1024)");
    c->add_option("--fail-above", a.failAbove,
                  "exit with status 3 when the worst channel's relative RMSE exceeds this");
    c->add_option("--threads", a.threads, "worker threads (default: all cores)");
    c->add_flag("--json", a.json, "JSON on stdout");
    c->add_flag("--force", a.force, "replace an existing --diff output");
}

DifferenceOutput differenceOutput(const CompareArgs& a) {
    return {a.diff, a.diffWidth, a.force};
}

CompareOptions compareOptions(const CompareArgs& a) {
    CompareOptions o;
    o.gridSize = a.grid;
    o.peak = a.peak;
    o.threads = a.threads;
    if (a.diffWidth < 2 || a.diffWidth % 2)
        throw Error(ErrorKind::Usage, "--diff-width must be even and positive");
    return o;
}

struct BatchArgs {
    std::string manifest, maxMemory, report, shard;
    int jobs = 1;
    bool force = false, dryRun = false, failFast = false, quiet = false;
};

// "K/N", or "/N" with K from the scheduler's environment.
void parseShard(const std::string& s, int* k, int* n) {
    const size_t slash = s.find('/');
    try {
        if (slash == std::string::npos) throw std::invalid_argument(s);
        *n = std::stoi(s.substr(slash + 1));
        if (slash == 0) {
            *k = shardIndexFromEnvironment();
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

int runBatchCommand(const BatchArgs& a) {
    const std::vector<BatchJob> jobs = loadManifest(a.manifest);
    BatchOptions o;
    o.jobs = a.jobs;
    if (a.jobs < 1) throw Error(ErrorKind::Usage, "-j must be at least 1");
    if (!a.maxMemory.empty()) o.maxMemory = parseByteSize(a.maxMemory, "--max-memory");
    o.force = a.force;
    o.dryRun = a.dryRun;
    o.failFast = a.failFast;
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
    const BatchResult r = runBatch(jobs, o);
    if (tty) std::fprintf(stderr, "\r\033[K");
    if (!a.report.empty()) writeTextFile(a.report, toJson(r) + "\n");
    for (const JobResult& j : r.jobs) {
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

int main(int argc, char** argv) {
    installSignalCleanup();
    CLI::App app{
        "envmap: convert HDR environment maps between layouts with filtered inverse mapping"};
    app.require_subcommand(1);
    app.set_version_flag("--version", "envmap 0.1.0");

    std::string infoPath, infoFrom, infoConv, infoArr;
    bool infoJson = false;
    auto* info = app.add_subcommand(
        "info", "print the layout, size, channels, value range, NaN/Inf count and flux");
    info->add_option("FILE", infoPath, "environment map (or a {face} / {half} pattern)")
        ->required();
    info->add_option("--from", infoFrom, "layout, overriding detection");
    info->add_option("--from-convention", infoConv, "convention: " + joinNames(conventionNames()));
    info->add_option("--from-arrangement", infoArr, "cube arrangement");
    info->add_flag("--json", infoJson, "JSON on stdout");

    struct Target {
        const char* name;
        LayoutKind kind;
        const char* help;
    };
    const Target targets[] = {
        {"to-cube", LayoutKind::Cube,
         "convert to a cube map (cross, strip, 3x2, OpenEXR cube or six files)"},
        {"to-latlong", LayoutKind::LatLong, "convert to a lat-long (equirectangular) map"},
        {"to-angular", LayoutKind::Angular, "convert to an angular light probe (Debevec)"},
        {"to-mirrorball", LayoutKind::MirrorBall, "convert to a mirror ball (OpenGL sphere map)"},
        {"to-paraboloid", LayoutKind::Paraboloid,
         "convert to a dual paraboloid (front | back, or {half} files)"},
        {"to-octahedral", LayoutKind::Octahedral,
         "convert to an octahedral map (--equal-area for Clarberg's)"},
    };
    std::vector<CliConvertArgs> args(std::size(targets));
    std::vector<CLI::App*> subs;
    for (size_t k = 0; k < std::size(targets); ++k) {
        auto* c = app.add_subcommand(targets[k].name, targets[k].help);
        addConvertOptions(c, args[k], targets[k].kind == LayoutKind::Cube,
                          targets[k].kind == LayoutKind::LatLong,
                          targets[k].kind == LayoutKind::Octahedral);
        subs.push_back(c);
    }

    CliRenderArgs ra;
    auto* rc = app.add_subcommand(
        "render", "render a perfectly reflective sphere, torus, cube or mesh lit by the map");
    addRenderOptions(rc, ra, false);
    CliRenderArgs pa;
    pa.fov = 90;
    auto* pc = app.add_subcommand("to-perspective",
                                  "extract a rectilinear (pinhole camera) view in any direction");
    addRenderOptions(pc, pa, true);

    AnalyzeArgs an;
    auto* anc = app.add_subcommand(
        "analyze", "texel solid angle, angular resolution and anisotropy of a layout or a file");
    anc->add_option("SUBJECT", an.subject,
                    "a layout (" + joinNames(layoutNames()) + ") or an environment-map file");
    anc->add_option("--size", an.size, "layout size (lat-long height; face / disc / square side)");
    anc->add_option("--width", an.width, "lat-long width (height = width / 2)");
    anc->add_option("--convention", an.convention, joinNames(conventionNames()) + " (default gl)");
    anc->add_option("--arrangement", an.arrangement, "cube arrangement (default hcross)");
    anc->add_option("--from", an.from, "a file's layout, overriding detection");
    anc->add_option("--from-convention", an.fromConvention, "a file's convention");
    anc->add_option("--from-arrangement", an.fromArrangement, "a file's cube arrangement");
    anc->add_option("--match", an.match,
                    "also print the size of this layout that matches the angular resolution");
    anc->add_option("--match-by", an.matchBy, "worst (default: the coarsest texel) or median");
    anc->add_option("--quantity", an.quantity,
                    "heatmap quantity: solid-angle (default), anisotropy, resolution");
    anc->add_option("--heatmap", an.heatmap, "write a false-colour PNG over the layout's image");
    anc->add_option("--heatmap-sphere", an.heatmapSphere,
                    "write the same on a common lat-long grid");
    anc->add_option("--sphere-width", an.sphereWidth,
                    "width of the --heatmap-sphere lat-long grid (default 1024)");
    anc->add_option("--report", an.report,
                    "write DIR/index.html comparing layouts at a texel budget");
    anc->add_option("--layouts", an.layouts,
                    "layouts of the report, comma-separated (default all)");
    anc->add_option("--texels", an.texels, "texel budget of the report (default 6000000)");
    anc->add_option("--threads", an.threads, "worker threads (default: all cores)");
    anc->add_flag("--json", an.json, "JSON on stdout");
    anc->add_flag("--force", an.force, "replace existing heatmap files");

    CompareArgs cmp;
    auto* cmpc = app.add_subcommand(
        "compare", "compare two environment maps in any layouts over a common set of directions");
    cmpc->add_option("A", cmp.a, "first map (the reference)")->required();
    cmpc->add_option("B", cmp.b, "second map")->required();
    cmpc->add_option("--from-a", cmp.fromA, "layout of A, overriding detection");
    cmpc->add_option("--from-b", cmp.fromB, "layout of B, overriding detection");
    addCompareOptions(cmpc, cmp);

    CompareArgs rt;
    auto* rtc = app.add_subcommand(
        "roundtrip", "convert a map to another layout and back and report what it cost");
    rtc->add_option("FILE", rt.a, "environment map")->required();
    rtc->add_option("--via", rt.via, "layout to go through: " + joinNames(layoutNames()))
        ->required();
    rtc->add_option("--size", rt.size,
                    "size of the --via layout (default: keep the angular resolution)");
    rtc->add_option("--convention", rt.convention, "convention of the --via layout");
    rtc->add_option("--arrangement", rt.arrangement, "cube arrangement of the --via layout");
    rtc->add_option("--from", rt.fromA, "layout of FILE, overriding detection");
    addCompareOptions(rtc, rt);

    BatchArgs ba;
    auto* bc =
        app.add_subcommand("batch", "run the conversions of a JSON manifest (docs/batch.md)");
    bc->add_option("MANIFEST", ba.manifest, "the manifest")->required();
    bc->add_option("-j,--jobs", ba.jobs, "jobs at once (threads per job: cores / jobs)");
    bc->add_option("--max-memory", ba.maxMemory,
                   "memory budget of all running jobs, e.g. 8G (default: half the RAM)");
    bc->add_flag("--force", ba.force, "redo jobs whose outputs are up to date");
    bc->add_flag("--dry-run", ba.dryRun, "list what would run and what is up to date");
    bc->add_flag("--fail-fast", ba.failFast, "start no new job after a failure");
    bc->add_option("--report", ba.report, "write per-job status, timing and errors as JSON");
    bc->add_option("--shard", ba.shard,
                   "K/N: run only the jobs of shard K of N (by a hash of the output path); /N "
                   "takes K from SLURM_ARRAY_TASK_ID or JOB_COMPLETION_INDEX");
    bc->add_flag("-q,--quiet", ba.quiet, "print nothing but errors");

    GenerateOptions gen;
    std::string genLayout = "latlong", genConv, genArr, genSun;
    double sunElev = -1, sunAzim = -1000;
    auto* g =
        app.add_subcommand("generate", "render a procedural HDR sky with a sun into any layout");
    g->add_option("OUTPUT", gen.output, "output file")->required();
    g->add_option("--layout", genLayout, "layout: " + joinNames(layoutNames()));
    g->add_option("--size", gen.size, "size (lat-long height; face / disc / square side)");
    g->add_option("--convention", genConv, joinNames(conventionNames()) + " (default gl)");
    g->add_option("--arrangement", genArr, "cube arrangement");
    g->add_option("--sun-elevation", sunElev, "sun elevation in degrees");
    g->add_option("--sun-azimuth", sunAzim, "sun azimuth in degrees from +Z towards +X");
    g->add_option("--sun-radiance", gen.sky.sunRadiance, "sun radiance");
    g->add_flag("--grid", gen.sky.orientationGrid,
                "draw a 15-degree grid and coloured axis markers");
    g->add_option("--supersample", gen.supersample, "samples per texel axis");
    bool genForce = false, genQuiet = false;
    g->add_flag("-q,--quiet", genQuiet, "print nothing but errors");
    std::string genFormat = "auto";
    g->add_flag("--force", genForce, "replace an existing output");
    g->add_option("--format", genFormat, "output pixel type: auto, half, float");
    g->add_option("--compression", gen.write.compression, "EXR compression");

    try {
        app.parse(argc, argv);
    } catch (const CLI::CallForHelp& e) {
        return app.exit(e);
    } catch (const CLI::CallForAllHelp& e) {
        return app.exit(e);
    } catch (const CLI::CallForVersion& e) {
        return app.exit(e);
    } catch (const CLI::ParseError& e) {
        std::string msg = e.what();
        std::cerr << "envmap: " << msg << " (see envmap --help)\n";
        return 2;
    }

    try {
        if (*info) {
            FileReport r = describeFile(infoPath, parseLayoutHints(infoFrom, infoConv, infoArr));
            std::cout << (infoJson ? toJson(r) + "\n" : toText(r));
            return 0;
        }
        for (size_t k = 0; k < subs.size(); ++k)
            if (*subs[k]) return runConvert(targets[k].kind, args[k]);
        if (*rc) return runRender(ra, false);
        if (*pc) return runRender(pa, true);
        if (*anc) return runAnalyze(an);
        if (*bc) return runBatchCommand(ba);
        if (*cmpc) {
            CompareFilesOptions o;
            o.a = cmp.a;
            o.b = cmp.b;
            o.hintsA = parseLayoutHints(cmp.fromA, "", "");
            o.hintsB = parseLayoutHints(cmp.fromB, "", "");
            o.compare = compareOptions(cmp);
            o.difference = differenceOutput(cmp);
            return printComparison(compareFiles(o), cmp);
        }
        if (*rtc) {
            RoundTripOptions o;
            o.input = rt.a;
            o.hints = parseLayoutHints(rt.fromA, "", "");
            o.via = parseOption<LayoutKind>("--via", rt.via, parseLayoutName, layoutNames());
            o.size = rt.size;
            const PresetChoice preset = parsePreset(rt.convention, rt.arrangement);
            o.convention = preset.convention;
            o.arrangement = preset.arrangement;
            o.compare = compareOptions(rt);
            o.difference = differenceOutput(rt);
            return printComparison(roundTripFile(o), rt);
        }
        if (*g) {
            gen.layout.kind =
                parseOption<LayoutKind>("--layout", genLayout, parseLayoutName, layoutNames());
            const PresetChoice preset = parsePreset(genConv, genArr);
            gen.layout.convention = preset.convention;
            gen.layout.arrangement = preset.arrangement;
            if (gen.size <= 0) throw Error(ErrorKind::Usage, "--size must be positive");
            if (sunElev > -1 || sunAzim > -1000) {
                const double e = (sunElev > -1 ? sunElev : 35.0) * kPi / 180,
                             az = (sunAzim > -1000 ? sunAzim : 140.0) * kPi / 180;
                gen.sky.sunDirection = {std::cos(e) * std::sin(az), std::sin(e),
                                        std::cos(e) * std::cos(az)};
            }
            gen.write.overwrite = genForce;
            gen.write.type =
                parseOption<PixelType>("--format", genFormat, parsePixelType, pixelTypeNames());
            const auto flux = generateFile(gen);
            if (!genQuiet)
                std::printf("%s (flux %.4f %.4f %.4f)\n", gen.output.c_str(), flux[0], flux[1],
                            flux[2]);
            return 0;
        }
    } catch (const Error& e) {
        std::cerr << "envmap: " << e.what() << "\n";
        return exitCode(e.kind());
    } catch (const std::bad_alloc&) {
        std::cerr << "envmap: out of memory (lower --size or raise --max-memory)\n";
        return 1;
    } catch (const std::exception& e) {
        std::cerr << "envmap: " << e.what() << "\n";
        return 1;
    }
    return 2;
}
