// The dispatch of resample(): which algorithm serves which filter (resample.h), and what
// every path shares (the source's flux, the output's).
#include <envmap/core/error.h>
#include <envmap/core/flux.h>
#include <envmap/core/parallel.h>
#include <envmap/core/resample.h>
#include <envmap/core/resample/exact_gather.h>
#include <envmap/core/resample/exact_scatter.h>
#include <envmap/core/resample/grid_symmetry.h>
#include <envmap/core/resample/mipmap_path.h>
#include <envmap/core/resample/path.h>

#include <algorithm>
#include <atomic>
#include <cmath>

namespace envmap {
namespace {

using resampling::GridSymmetry;

// The largest |value| of each of the nc channels of a row of n texels, into m (zeroed).
// For RGB, four texels (12 values) at a time in 12 running maxima, which the compiler keeps
// in vector registers; channel c is every third of them. (A texel loop is scalar: the
// scatter's pre-pass took a quarter of its time at 64x.)
void rowMaxAbs(const float* row, int n, int nc, float* m) {
    int i = 0;
    if (nc == 3) {
        float m12[12] = {};
        for (; i + 4 <= n; i += 4, row += 12)
            for (int k = 0; k < 12; ++k) m12[k] = std::max(m12[k], std::abs(row[k]));
        for (int k = 0; k < 12; ++k) m[k % 3] = std::max(m[k % 3], m12[k]);
    }
    for (; i < n; ++i, row += nc)
        for (int c = 0; c < nc; ++c) m[c] = std::max(m[c], std::abs(row[c]));
}

// What the exact paths need to know of the source before they start, in one pass: whether
// every value is finite, its flux (summed as computeFlux does: per row in double, rows in
// order) and each channel's largest |value| (the scatter's fixed-point scale).
struct SourceScan {
    bool finite = true;
    std::vector<double> flux, maxAbs;
};

SourceScan scanSource(const Image& src, const Layout& from, int threads) {
    const int nc = src.channels;
    std::vector<float> rowMax(static_cast<size_t>(src.height) * nc, 0.0f);
    std::vector<double> rowSums(static_cast<size_t>(src.height) * nc, 0.0);
    std::atomic<bool> finite{true};
    parallelFor(src.height, threads, [&](int j) {
        std::vector<double> om(src.width);
        from.rowSolidAngles(j, om.data());
        const float* row = src.at(0, j);
        size_t bad = 0;
        rowFlux(row, om.data(), src.width, nc, rowSums.data() + static_cast<size_t>(j) * nc, &bad);
        rowMaxAbs(row, src.width, nc, rowMax.data() + static_cast<size_t>(j) * nc);
        if (bad) finite = false;
    });
    SourceScan s;
    s.finite = finite;
    s.maxAbs.assign(nc, 0.0);
    for (size_t k = 0; k < rowMax.size(); ++k)
        s.maxAbs[k % nc] = std::max(s.maxAbs[k % nc], double(rowMax[k]));
    s.flux.assign(nc, 0.0);
    for (int j = 0; j < src.height; ++j)
        for (int c = 0; c < nc; ++c) s.flux[c] += rowSums[static_cast<size_t>(j) * nc + c];
    return s;
}

void checkSize(const Image& src, const Layout& from) {
    if (src.width != from.width() || src.height != from.height())
        throw Error(ErrorKind::Usage,
                    "image is " + std::to_string(src.width) + "x" + std::to_string(src.height) +
                        " but its layout " + from.spec().describe() + " expects " +
                        std::to_string(from.width()) + "x" + std::to_string(from.height()));
}

bool integrates(Filter f) {
    return f == Filter::Area || f == Filter::Exact;
}

// Runs `path` (scan: the source's, for the scatter and the gather; workers: the scatter's).
ResampleResult run(resampling::Path path, const Image& src, const Layout& from, const Layout& to,
                   const ResampleOptions& opt, int threads, SourceScan& scan, int workers) {
    using resampling::Path;
    if (path == Path::MipMap) {
        ResampleOptions mip = opt;
        if (integrates(opt.filter)) mip.filter = Filter::Fast;
        return resampling::mipMapResample(src, from, to, mip, threads);
    }
    if (!integrates(opt.filter) || !scan.finite)
        throw Error(ErrorKind::Usage, std::string("the ") + resampling::pathName(path) +
                                          " takes the area and exact filters on finite sources");
    ResampleResult res;
    res.fluxIn = std::move(scan.flux);
    res.image = Image::uninitialized(to.width(), to.height(), src.channels, src.channelNames);
    res.image.metadata = src.metadata;
    std::atomic<int> rowsDone{0};
    auto progress = [&](int rows, int of) {
        const int done = rowsDone += rows;
        if (opt.progress) opt.progress(static_cast<double>(done) / of);
    };
    // Both exact paths compute one texel per orbit of the grids' shared symmetries.
    std::vector<GridSymmetry> syms = resampling::gridSymmetries(from, to);
    if (!opt.useSymmetry) syms.resize(1);
    if (path == Path::Scatter)
        resampling::scatter(src, from, to, std::move(syms), scan.maxAbs, threads,
                            std::max(1, workers), progress, res.image);
    else
        resampling::gather(src, from, to, std::move(syms), opt.filter == Filter::Area, threads,
                           progress, res.image);
    res.fluxOut = computeFlux(res.image, to, threads);
    res.relativeFluxDifference = relativeFluxDifference(res.fluxIn, res.fluxOut);
    return res;
}

}  // namespace

namespace resampling {

const char* pathName(Path path) {
    switch (path) {
        case Path::Scatter:
            return "scatter";
        case Path::Gather:
            return "gather";
        case Path::MipMap:
            break;
    }
    return "mipmap";
}

Path choosePath(Filter filter, bool finiteSource, int scatterWorkers) {
    if (!integrates(filter)) return Path::MipMap;
    if (!finiteSource) {
        if (filter == Filter::Exact)
            throw Error(ErrorKind::Input,
                        "the exact filter integrates the source, which holds NaN or infinite "
                        "values",
                        Remedy::NonFinite);
        return Path::MipMap;
    }
    return scatterWorkers >= 1 ? Path::Scatter : Path::Gather;
}

Path pathFor(const Image& src, const Layout& from, const Layout& to, const ResampleOptions& opt) {
    checkSize(src, from);
    if (!integrates(opt.filter)) return Path::MipMap;
    const int threads = resolveThreads(opt.threads);
    return choosePath(opt.filter, scanSource(src, from, threads).finite,
                      scatterThreads(src, to, threads));
}

ResampleResult resampleAlong(Path path, const Image& src, const Layout& from, const Layout& to,
                             const ResampleOptions& opt) {
    checkSize(src, from);
    const int threads = resolveThreads(opt.threads);
    SourceScan scan;
    if (path != Path::MipMap) scan = scanSource(src, from, threads);
    return run(path, src, from, to, opt, threads, scan,
               path == Path::Scatter ? scatterThreads(src, to, threads) : 0);
}

}  // namespace resampling

ResampleResult resample(const Image& src, const Layout& from, const Layout& to,
                        const ResampleOptions& opt) {
    checkSize(src, from);
    const int threads = resolveThreads(opt.threads);
    SourceScan scan;
    if (integrates(opt.filter)) scan = scanSource(src, from, threads);
    const int workers = integrates(opt.filter) ? resampling::scatterThreads(src, to, threads) : 0;
    return run(resampling::choosePath(opt.filter, scan.finite, workers), src, from, to, opt,
               threads, scan, workers);
}

}  // namespace envmap
