#include <envmap/tasks/compare_files.h>
#include <envmap/tasks/convert.h>

namespace envmap {

namespace {

Image readLinear(const std::string& path, const LayoutHints& hints, Detection* det,
                 const StepProgress& progress, const char* step) {
    FileInfo info;
    std::function<void(double)> reading;
    if (progress) reading = [&](double f) { progress(step, f); };
    return readLinearEnvironment(path, hints, 0, "", "", det, &info, reading);
}

CompareOptions comparing(CompareOptions c, const StepProgress& progress) {
    if (progress && !c.progress) c.progress = [progress](double f) { progress("comparing", f); };
    return c;
}

void writeDifference(const Comparison& c, const DifferenceOutput& d, int threads) {
    if (d.path.empty()) return;
    Image diff = differenceLatLong(c, d.width, threads);
    tagLayout(diff, LayoutSpec::withSize(LayoutKind::LatLong, d.width / 2));
    WriteOptions wo = d.write;
    wo.type = PixelType::Float;
    writeImage(d.path, diff, wo);
}

}  // namespace

Comparison compareFiles(const CompareFilesOptions& given) {
    CompareFilesOptions o = given;
    o.difference.write = guardingInputs(o.difference.write, {o.a, o.b});
    if (!o.difference.path.empty()) checkOutputPaths({o.difference.path}, o.difference.write);
    Detection da, db;
    const Image a = readLinear(o.a, o.hintsA, &da, o.progress, "reading A");
    const Image b = readLinear(o.b, o.hintsB, &db, o.progress, "reading B");
    auto la = makeLayout(da.spec), lb = makeLayout(db.spec);
    Comparison c = compareMaps(a, *la, b, *lb, comparing(o.compare, o.progress));
    writeDifference(c, o.difference, o.compare.threads);
    return c;
}

Comparison roundTripFile(const RoundTripOptions& given) {
    RoundTripOptions o = given;
    o.difference.write = guardingInputs(o.difference.write, {o.input});
    if (!o.difference.path.empty()) checkOutputPaths({o.difference.path}, o.difference.write);
    Detection d;
    const Image img = readLinear(o.input, o.hints, &d, o.progress, "reading");
    auto L = makeLayout(d.spec);
    const int size = o.size > 0 ? o.size : matchingSize(*L, o.via);
    Comparison c =
        roundTrip(img, *L, LayoutSpec::withSize(o.via, size, o.convention, o.arrangement),
                  comparing(o.compare, o.progress));
    writeDifference(c, o.difference, o.compare.threads);
    return c;
}

}  // namespace envmap
