#include <envmap/error.h>
#include <envmap/flux.h>
#include <envmap/parallel.h>
#include <envmap/pyramid.h>
#include <envmap/resample.h>

#include <algorithm>
#include <atomic>
#include <cmath>

namespace envmap {
namespace {

// Taps at most one level texel apart, with a quarter-texel allowance so that footprints
// barely above a texel (the common case of a same-resolution conversion) take one tap.
constexpr double kTapSpacing = 1.0, kTapSlack = 0.25;

// Source-pixel lengths of the output texel's two edges: columns of
// F = (Js^T Js)^-1 Js^T Jo. Degenerate source Jacobians (a lat-long pole, a disc rim)
// give an unbounded footprint, which the caller clamps.
void footprint(const Jacobian& js, const Jacobian& jo, double* a, double* b) {
    const double g11 = dot(js.dx, js.dx), g12 = dot(js.dx, js.dy), g22 = dot(js.dy, js.dy);
    const double det = g11 * g22 - g12 * g12;
    if (!(det > 1e-300)) {
        *a = *b = HUGE_VAL;
        return;
    }
    auto column = [&](Vec3 t) {
        const double r1 = dot(js.dx, t), r2 = dot(js.dy, t);
        const double x = (g22 * r1 - g12 * r2) / det, y = (g11 * r2 - g12 * r1) / det;
        return std::sqrt(x * x + y * y);
    };
    *a = column(jo.dx);
    *b = column(jo.dy);
}

// Where the first-order footprint is large (heavy minification, or a source rim where the
// source Jacobian is singular, as at the angular map's -Z rim), measure it instead by the
// source positions of the output texel's chord ends, when they lie in one source chart
// and do not straddle a wrap.
void secantFootprint(const Layout& from, Vec3 d, const Jacobian& chords, double* a, double* b) {
    const Vec2 p = from.position(d);
    const int c = from.chart(p);
    double len[2];
    for (int k = 0; k < 2; ++k) {
        const Vec3 half = 0.5 * (k == 0 ? chords.dx : chords.dy);
        const Vec2 p0 = from.position(normalize(d - half)), p1 = from.position(normalize(d + half));
        if (from.chart(p0) != c || from.chart(p1) != c) return;
        const double dx = p1.x - p0.x, dy = p1.y - p0.y;
        if (std::abs(dx) > 0.5 * from.width() || std::abs(dy) > 0.5 * from.height()) return;
        len[k] = std::hypot(dx, dy);
    }
    *a = len[0];
    *b = len[1];
}

}  // namespace

ResampleResult resample(const Image& src, const Layout& from, const Layout& to,
                        const ResampleOptions& opt) {
    if (src.width != from.width() || src.height != from.height())
        throw Error(ErrorKind::Usage,
                    "image is " + std::to_string(src.width) + "x" + std::to_string(src.height) +
                        " but its layout " + from.spec().describe() + " expects " +
                        std::to_string(from.width()) + "x" + std::to_string(from.height()));
    const int threads = resolveThreads(opt.threads);
    const int nc = src.channels;
    const bool filtered = opt.filter == Filter::Area || opt.filter == Filter::Gaussian;
    // Point sampling reads level 0 only.
    Pyramid pyr(src, from, threads, filtered ? -1 : 0);
    const int cap = std::max(1, opt.maxSamplesPerAxis);
    std::vector<std::vector<FilterTap>> taps(static_cast<size_t>(cap) * cap);
    if (filtered)
        for (int m = 1; m <= cap; ++m)
            for (int n = 1; n <= cap; ++n)
                taps[(m - 1) * cap + (n - 1)] = filterTaps(opt.filter, n, m);
    const int maxLevel = filtered ? pyr.levels() - 1 : 0;
    const double maxLen = std::max(from.width(), from.height());

    ResampleResult res;
    res.image = Image::uninitialized(to.width(), to.height(), nc, src.channelNames);
    res.image.metadata = src.metadata;
    Image& out = res.image;
    std::atomic<int> rowsDone{0};
    std::vector<double> rowFlux(static_cast<size_t>(out.height) * nc, 0.0);

    parallelFor(out.height, threads, [&](int j) {
        std::vector<float> sample(nc);
        std::vector<double> acc(nc);
        for (int i = 0; i < out.width; ++i) {
            float* o = out.at(i, j);
            Vec2 c{i + 0.5, j + 0.5};
            Vec3 d;
            Jacobian jo;
            int minTaps = 1;
            if (filtered && to.texelPartial(i, j)) minTaps = 4;
            for (int k = 0; k < nc; ++k) o[k] = 0.0f;
            if (!(filtered && !to.singularRim() ? to.directionAndJacobian(c, &d, &jo)
                                                : to.direction(c, &d))) {
                // A rim texel whose centre is outside the valid region still covers part
                // of it (its solid angle is that part): integrate over the part inside.
                if (!filtered || !(to.texelSolidAngle(i, j) > 0)) continue;  // stays 0
                c = to.nearestValid(c);
                if (!to.direction(c, &d)) continue;
                jo = to.jacobian(c);
                minTaps = 4;
            }
            if (opt.filter == Filter::Nearest) {
                pyr.nearest(d, o);
                continue;
            }
            if (opt.filter == Filter::Bilinear) {
                pyr.bilinear(0, d, o);
                continue;
            }
            double a, b;
            // Where the output's derivative diverges (the mirror ball's rim) a texel is far
            // larger than the derivative at its centre says: use chords across it.
            const Vec2 mid{i + 0.5, j + 0.5};  // c may have moved to the valid part
            Jacobian chords;
            if (to.singularRim()) {
                const int ch = to.chart(c);
                chords = {to.extendedDirection({mid.x + 0.5, mid.y}, ch) -
                              to.extendedDirection({mid.x - 0.5, mid.y}, ch),
                          to.extendedDirection({mid.x, mid.y + 0.5}, ch) -
                              to.extendedDirection({mid.x, mid.y - 0.5}, ch)};
            } else {
                chords = jo;
            }
            const Jacobian js = from.jacobianAt(d);
            footprint(js, chords, &a, &b);
            if (std::max(a, b) > 8) secantFootprint(from, d, chords, &a, &b);
            a = std::min(a, maxLen), b = std::min(b, maxLen);
            const double lmin = std::min(a, b), lmax = std::max(a, b);
            int level = lmin >= 2 ? std::ilogb(lmin) - 1 : 0;
            // Direction-space bound: a level's texels must not be larger, along their
            // longer side, than the output texel along its shorter side. This keeps the
            // level sensible where the source's pixel-space footprint is meaningless (the
            // -Z rim of an angular map, a lat-long pole): there the taps do the work.
            if (level > 0 || lmax > cap) {  // only then can the bound bite
                const double srcExtent = std::max(length(js.dx), length(js.dy));
                const double outExtent = std::min(length(chords.dx), length(chords.dy));
                int dirLevel = maxLevel;
                if (srcExtent > 0 && outExtent > 0)
                    dirLevel =
                        std::clamp(std::ilogb(std::min(outExtent / srcExtent, 1e30)), 0, maxLevel);
                level = std::min(level, dirLevel);
                while (lmax / std::ldexp(1.0, level) > cap && level < dirLevel) ++level;
            }
            level = std::clamp(level, 0, maxLevel);
            const double scale = std::ldexp(1.0, level);
            const int n = std::clamp(
                static_cast<int>(std::ceil(a / (kTapSpacing * scale) - kTapSlack)), minTaps, cap);
            const int m = std::clamp(
                static_cast<int>(std::ceil(b / (kTapSpacing * scale) - kTapSlack)), minTaps, cap);
            if (n == 1 && m == 1 && opt.filter == Filter::Area) {
                pyr.bilinear(level, d, o);
                continue;
            }
            const int chart = to.chart(mid);
            std::fill(acc.begin(), acc.end(), 0.0);
            double wsum = 0;
            for (const FilterTap& t : taps[(m - 1) * cap + (n - 1)]) {
                Vec3 td;
                const double w = t.weight * to.tap({mid.x + t.dx, mid.y + t.dy}, chart, &td);
                if (!(w > 0)) continue;
                pyr.bilinear(level, td, sample.data());
                for (int k = 0; k < nc; ++k) acc[k] += w * sample[k];
                wsum += w;
            }
            if (wsum > 0) {
                for (int k = 0; k < nc; ++k) o[k] = static_cast<float>(acc[k] / wsum);
            } else {
                pyr.bilinear(level, d, o);
            }
        }
        // Output flux of this row, summed over rows in order below (thread-count independent).
        std::vector<double> om(out.width);
        to.rowSolidAngles(j, om.data());
        double* rf = &rowFlux[static_cast<size_t>(j) * nc];
        for (int i = 0; i < out.width; ++i) {
            if (!(om[i] > 0)) continue;
            const float* o = out.at(i, j);
            for (int k = 0; k < nc; ++k)
                if (std::isfinite(o[k])) rf[k] += om[i] * o[k];
        }
        const int done = ++rowsDone;
        if (opt.progress) opt.progress(static_cast<double>(done) / out.height);
    });

    res.fluxIn = pyr.flux();
    res.fluxOut.assign(nc, 0.0);
    for (int j = 0; j < out.height; ++j)
        for (int k = 0; k < nc; ++k) res.fluxOut[k] += rowFlux[static_cast<size_t>(j) * nc + k];
    res.relativeFluxDifference = relativeFluxDifference(res.fluxIn, res.fluxOut);
    return res;
}

}  // namespace envmap
