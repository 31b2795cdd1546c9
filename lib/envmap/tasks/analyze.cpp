// The `envmap analyze` task: what to analyze, which pictures and report to write.
#include <envmap/analysis/analysis.h>
#include <envmap/analysis/heatmap.h>
#include <envmap/analysis/report.h>
#include <envmap/core/error.h>
#include <envmap/io/face_patterns.h>
#include <envmap/io/image_io.h>
#include <envmap/tasks/analyze.h>
#include <envmap/tasks/pipeline.h>

#include <filesystem>

namespace envmap {
namespace {

// A heatmap picture (renderHeatmap: sRGB-encoded, and tagged so) as an 8-bit file.
void writePicture(const std::string& path, const Image& picture, const WriteOptions& write) {
    WriteOptions wo = write;
    wo.type = PixelType::UInt8;
    writeImage(path, picture, wo);
}

void writeHeatmap(const std::string& path, const Image& values, const std::string& title,
                  const WriteOptions& write) {
    HeatmapOptions ho;
    ho.title = title;
    writePicture(path, renderHeatmap(values, ho), write);
}

// The report's files in `dir`: all finished before any is renamed into place, so that a
// failure leaves the previous report whole. Returns the verdict.
std::string writeReport(const std::string& dir, const ReportOptions& options,
                        const WriteOptions& write) {
    WriteOptions together = write;
    OutputGroup group;
    together.group = &group;
    const Report report = makeReport(options);
    for (const ReportFile& f : report.files) {
        const std::string path = (std::filesystem::path(dir) / f.name).string();
        if (f.picture.width > 0)
            writePicture(path, f.picture, together);
        else
            writeTextFile(path, f.text, together);
    }
    group.commit();
    return report.verdict.text;
}

std::string title(Quantity q, const LayoutSpec& s) {
    const std::string unit = quantityUnit(q);
    return s.describe() + ": " + quantityName(q) + (unit.empty() ? "" : " (" + unit + ")");
}

}  // namespace

AnalyzeResult analyze(const AnalyzeOptions& given) {
    AnalyzeOptions o = given;
    if (!parseLayoutName(o.subject)) o.write = guardingInputs(o.write, {o.subject});
    ReportOptions ro;
    ro.layouts = o.reportLayouts;
    ro.arrangements = o.reportArrangements;
    ro.texelBudget = o.reportTexels;
    ro.threads = o.threads;
    if (o.progress) ro.progress = [&o](double f) { o.progress("analysing layouts", f); };
    {
        std::vector<std::string> outputs;
        for (const std::string* p : {&o.heatmap, &o.heatmapSphere})
            if (!p->empty()) outputs.push_back(*p);
        if (!o.reportDir.empty())
            for (const std::string& f : reportFileNames(ro))
                outputs.push_back((std::filesystem::path(o.reportDir) / f).string());
        checkOutputPaths(outputs, o.write);
    }
    AnalyzeResult r;
    if (!o.reportDir.empty()) {
        r.verdict = writeReport(o.reportDir, ro, o.write);
        r.written.push_back((std::filesystem::path(o.reportDir) / "index.html").string());
    }
    if (o.subject.empty()) {
        if (o.reportDir.empty())
            throw Error(ErrorKind::Usage,
                        "analyze needs a subject (a layout name or a file) or a report folder");
        return r;
    }
    LayoutSpec spec;
    if (auto kind = parseLayoutName(o.subject)) {
        if (o.size <= 0)
            throw Error(ErrorKind::Usage, std::string("analyze ") + o.subject + " needs a size");
        spec = LayoutSpec::withSize(*kind, o.size, o.convention, o.arrangement);
    } else {
        std::error_code ec;
        if (!std::filesystem::exists(o.subject, ec) && !isFacePattern(o.subject) &&
            !isHalfPattern(o.subject)) {
            std::string names;
            for (LayoutKind k : allLayoutKinds())
                names += (names.empty() ? "" : ", ") + std::string(layoutName(k));
            throw Error(ErrorKind::Usage,
                        o.subject + ": neither a layout (" + names + ") nor an existing file");
        }
        Detection det;
        FileInfo info;
        std::function<void(double)> reading;
        if (o.progress) reading = [&o](double f) { o.progress("reading", f); };
        readEnvironment(o.subject, o.hints, 0, &det, &info, reading);
        spec = det.spec;
    }
    auto L = makeLayout(spec);
    r.analysis = analyzeLayout(*L, o.threads);
    if (o.match) {
        const int n = matchingLayoutSize(*o.match, *r.analysis, o.matchBy, o.convention,
                                         o.arrangement, o.threads);
        r.matched = LayoutSpec::withSize(*o.match, n, o.convention, o.arrangement);
    }
    if (!o.heatmap.empty()) {
        writeHeatmap(o.heatmap, quantityImage(*L, o.quantity, o.threads), title(o.quantity, spec),
                     o.write);
        r.written.push_back(o.heatmap);
    }
    if (!o.heatmapSphere.empty()) {
        writeHeatmap(o.heatmapSphere, quantityOnSphere(*L, o.quantity, o.sphereWidth, o.threads),
                     title(o.quantity, spec) + " on a lat-long grid", o.write);
        r.written.push_back(o.heatmapSphere);
    }
    return r;
}

}  // namespace envmap
