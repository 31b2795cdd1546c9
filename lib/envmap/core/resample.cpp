#include <envmap/core/error.h>
#include <envmap/core/flux.h>
#include <envmap/core/footprint.h>
#include <envmap/core/parallel.h>
#include <envmap/core/pyramid.h>
#include <envmap/core/resample.h>
#include <envmap/core/solid_angle.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>

namespace envmap {
namespace {

using detail::ceilCount;
using detail::footprint;
using detail::secantFootprint;

// Output cells: kCell x kCell texels whose map into the source is interpolated from a few
// exact points where that is accurate (see Resampler::cell). A work item is a row of cells.
constexpr int kCell = 16;
// Most samples per axis and per texel of the interpolated path (ResampleOptions caps the
// count lower or the exact path takes the texel).
constexpr int kMaxSamples = 16, kMaxTaps = kMaxSamples * kMaxSamples;
// Largest interpolation error accepted for the tap positions of the interpolated path, as
// a fraction of the smaller of the source level's texel and the output texel's footprint
// (magnified sources, as near a mirror ball's rim, need the latter: an error there is a
// shift of the whole texel, and a systematic one). The exact path takes over beyond it.
constexpr double kMaxBend = 0.05;

// The interpolation error allowed for a footprint whose shorter side is lmin source pixels,
// read at a level of texel size `scale` source pixels.
double bendTolerance(double lmin, double scale) {
    return kMaxBend * std::min(lmin, scale);
}

// A point of the output grid, evaluated with the formula of its cell's chart: its source
// position at level 0 and the output's area element there (0: outside the valid region).
struct Point {
    Vec2 p;
    double area = 0;
};

// A quadratic a + b t + c t^2 in each of source x, source y and the output's area element:
// the cell's fit along one row (fixed v), as a function of u.
struct RowCurve {
    double x[3], y[3], w[3];
};

// A cell's biquadratic fit: the exact points g[v][u] at (x0 + u sx / 2, y0 + v sy / 2), the
// fit in the power basis (c[component][v power][u power]; components x, y, area), and the
// fit's measured error bound in source pixels.
struct CellFit {
    Point g[3][3];
    int x0 = 0, y0 = 0, sx = 1, sy = 1;
    double bound = HUGE_VAL;
    double c[3][3][3] = {};
    bool wholeInside = false;  // every texel of the cell lies wholly in the valid region
    // Per source level: whether every tap of the cell reads interior blocks of one chart
    // (-1: not known yet).
    mutable signed char interior[32] = {};
    // The cell's image in the source (level 0 pixels), grown by the fit's largest
    // overshoot between its nodes and by its error bound.
    double xmin = 0, xmax = 0, ymin = 0, ymax = 0;

    // The power-basis coefficients of the quadratic through f(0), f(1/2), f(1).
    static void powerBasis(double f0, double f1, double f2, double* out) {
        out[0] = f0, out[1] = -3 * f0 + 4 * f1 - f2, out[2] = 2 * f0 - 4 * f1 + 2 * f2;
    }
    void fitPowerBasis() {
        for (int comp = 0; comp < 3; ++comp) {
            auto value = [&](int v, int u) {
                const Point& q = g[v][u];
                return comp == 0 ? q.p.x : comp == 1 ? q.p.y : q.area;
            };
            double byRow[3][3];  // [v node][u power]
            for (int v = 0; v < 3; ++v) powerBasis(value(v, 0), value(v, 1), value(v, 2), byRow[v]);
            for (int pu = 0; pu < 3; ++pu) {
                double col[3];
                powerBasis(byRow[0][pu], byRow[1][pu], byRow[2][pu], col);
                for (int pv = 0; pv < 3; ++pv) c[comp][pv][pu] = col[pv];
            }
        }
    }
    // The fit along the row at cell coordinate v (0..1).
    RowCurve row(double v) const {
        RowCurve r;
        double* dst[3] = {r.x, r.y, r.w};
        for (int comp = 0; comp < 3; ++comp)
            for (int pu = 0; pu < 3; ++pu)
                dst[comp][pu] = c[comp][0][pu] + v * (c[comp][1][pu] + v * c[comp][2][pu]);
        return r;
    }
    // The fit's source position at (u, v).
    Vec2 at(double u, double v) const {
        const RowCurve r = row(v);
        return {r.x[0] + u * (r.x[1] + u * r.x[2]), r.y[0] + u * (r.y[1] + u * r.y[2])};
    }
    // d/dv of row(v).
    RowCurve rowDerivative(double v) const {
        RowCurve r;
        double* dst[3] = {r.x, r.y, r.w};
        for (int comp = 0; comp < 3; ++comp)
            for (int pu = 0; pu < 3; ++pu) dst[comp][pu] = c[comp][1][pu] + 2 * v * c[comp][2][pu];
        return r;
    }
};

// Everything one resample() call shares between its worker threads.
class Resampler {
  public:
    Resampler(const Image& src, const Layout& from, const Layout& to, const ResampleOptions& opt,
              int threads)
        : from_(from),
          to_(to),
          opt_(opt),
          nc_(src.channels),
          filtered_(opt.filter == Filter::Area || opt.filter == Filter::Gaussian),
          // The interpolated path places taps inside the texel (the area filter's support,
          // and bilinear's one tap at the centre), and its level k > 0 positions are level-0
          // positions scaled by 2^-k, which holds for centre-sampled sources only.
          interpolated_((opt.filter == Filter::Area || opt.filter == Filter::Bilinear) &&
                        !opt.exactMap && opt.maxSamplesPerAxis <= kMaxSamples),
          scaledLevels_(!from.spec().edgeSampled()),
          pyr_(src, from, threads, filtered_ ? -1 : 0),
          cap_(std::max(1, opt.maxSamplesPerAxis)),
          maxLevel_(filtered_ ? pyr_.levels() - 1 : 0),
          chooser_{cap_, maxLevel_, double(std::max(from.width(), from.height()))} {
        taps_.resize(static_cast<size_t>(cap_) * cap_);
        if (filtered_)
            for (int m = 1; m <= cap_; ++m)
                for (int n = 1; n <= cap_; ++n)
                    taps_[(m - 1) * cap_ + (n - 1)] = filterTaps(opt.filter, n, m);
    }

    const Pyramid& pyramid() const { return pyr_; }

    // Output rows [j0, j1) into `out`; rowFluxes[j * nc + k] receives row j's flux.
    void block(Image& out, int j0, int j1, double* rowFluxes) const {
        const int w = out.width;
        std::vector<float> sample(nc_);
        std::vector<double> acc(nc_), om(w);
        if (interpolated_) {
            for (int x0 = 0; x0 < w; x0 += kCell)
                cell(out, x0, j0, std::min(kCell, w - x0), j1 - j0, sample.data(), acc.data());
        } else {
            for (int j = j0; j < j1; ++j)
                for (int i = 0; i < w; ++i) texel(i, j, out.at(i, j), sample.data(), acc.data());
        }
        for (int j = j0; j < j1; ++j) {
            // Output flux of this row, summed over rows in order by the caller
            // (thread-count independent).
            to_.rowSolidAngles(j, om.data());
            rowFlux(out.at(0, j), om.data(), w, nc_, rowFluxes + static_cast<size_t>(j) * nc_);
        }
    }

  private:
    Point point(double x, double y, int chart) const {
        Point q;
        Vec3 d;
        q.area = to_.tap({x, y}, chart, &d);
        if (q.area > 0) q.p = from_.lookupPosition(d);
        return q;
    }

    // The sx x sy texels at (x0, y0). Their map into the source (output position ->
    // direction -> source position) is evaluated exactly on the cell's 3x3 grid (corners,
    // edge midpoints, centre) and interpolated biquadratically in between. `bound` is the
    // interpolant's error measured at four more exact points, the quarter points (1/4 or
    // 3/4, 1/4 or 3/4) of the cell: a biquadratic reproduces every term up to x^2 y^2, the
    // leading x^3 and y^3 terms' errors peak near quarter points, and the four see each
    // quadrant, which matters where the map is not polynomial (near a singular rim). Where
    // the cell lies in one output chart, every point is valid and the bound is small
    // enough, every texel's taps are placed on the fit (fastTexel). Otherwise the cell is
    // split, down to single texels, and what still fails takes the exact path.
    void cell(Image& out, int x0, int y0, int sx, int sy, float* sample, double* acc) const {
        const int ch = to_.chart({x0 + 0.5, y0 + 0.5});
        bool ok = ch >= 0 && to_.chart({x0 + sx - 0.5, y0 + 0.5}) == ch &&
                  to_.chart({x0 + 0.5, y0 + sy - 0.5}) == ch &&
                  to_.chart({x0 + sx - 0.5, y0 + sy - 0.5}) == ch;
        CellFit fit;
        fit.x0 = x0, fit.y0 = y0, fit.sx = sx, fit.sy = sy;
        auto& g = fit.g;
        for (int b = 0; b < 3 && ok; ++b)
            for (int a = 0; a < 3 && ok; ++a) {
                g[b][a] = point(x0 + 0.5 * a * sx, y0 + 0.5 * b * sy, ch);
                ok = g[b][a].area > 0;
            }
        if (ok) {
            fit.fitPowerBasis();
            std::fill(std::begin(fit.interior), std::end(fit.interior), -1);
            // A quadratic through f(0), f(1/2), f(1) strays from their range by at most
            // |f(0) - 2 f(1/2) + f(1)| / 8 on [0, 1]; a biquadratic by the sum over both
            // directions of the largest such term.
            double bendX = 0, bendY = 0;
            fit.xmin = fit.ymin = HUGE_VAL;
            fit.xmax = fit.ymax = -HUGE_VAL;
            for (int k = 0; k < 3; ++k) {
                const Point &r0 = g[k][0], &r1 = g[k][1], &r2 = g[k][2];
                const Point &c0 = g[0][k], &c1 = g[1][k], &c2 = g[2][k];
                bendX = std::max({bendX, std::abs(r0.p.x - 2 * r1.p.x + r2.p.x),
                                  std::abs(r0.p.y - 2 * r1.p.y + r2.p.y)});
                bendY = std::max({bendY, std::abs(c0.p.x - 2 * c1.p.x + c2.p.x),
                                  std::abs(c0.p.y - 2 * c1.p.y + c2.p.y)});
                for (int a = 0; a < 3; ++a) {
                    fit.xmin = std::min(fit.xmin, g[k][a].p.x);
                    fit.xmax = std::max(fit.xmax, g[k][a].p.x);
                    fit.ymin = std::min(fit.ymin, g[k][a].p.y);
                    fit.ymax = std::max(fit.ymax, g[k][a].p.y);
                }
            }
            fit.wholeInside = to_.inside({double(x0), double(y0)}) &&
                              to_.inside({double(x0 + sx), double(y0)}) &&
                              to_.inside({double(x0), double(y0 + sy)}) &&
                              to_.inside({double(x0 + sx), double(y0 + sy)});
            fit.bound = 0;
            for (double v : {0.25, 0.75})
                for (double u : {0.25, 0.75}) {
                    const Point exact = point(x0 + u * sx, y0 + v * sy, ch);
                    const Vec2 f = fit.at(u, v);
                    ok = ok && exact.area > 0;
                    const double ex = exact.p.x - f.x, ey = exact.p.y - f.y;
                    fit.bound = std::max(fit.bound, std::sqrt(ex * ex + ey * ey));
                }
            const double margin = (bendX + bendY) / 8 + fit.bound;
            fit.xmin -= margin, fit.ymin -= margin, fit.xmax += margin, fit.ymax += margin;
        }
        if (ok) {
            // The level most texels of the cell will read (cf. choose()): the bound must
            // hold for it.
            const double a = std::hypot(g[0][2].p.x - g[0][0].p.x, g[0][2].p.y - g[0][0].p.y) / sx;
            const double b = std::hypot(g[2][0].p.x - g[0][0].p.x, g[2][0].p.y - g[0][0].p.y) / sy;
            const double lmin = std::min(a, b);
            const int level = std::clamp(detail::levelForFootprint(lmin), 0, maxLevel_);
            ok = fit.bound <= bendTolerance(lmin, double(1 << level));
        }
        if (!ok) {
            if (sx > 1 || sy > 1) {
                const int hx = (sx + 1) / 2, hy = (sy + 1) / 2;
                cell(out, x0, y0, hx, hy, sample, acc);
                if (sx > hx) cell(out, x0 + hx, y0, sx - hx, hy, sample, acc);
                if (sy > hy) cell(out, x0, y0 + hy, hx, sy - hy, sample, acc);
                if (sx > hx && sy > hy) cell(out, x0 + hx, y0 + hy, sx - hx, sy - hy, sample, acc);
                return;
            }
            for (int j = y0; j < y0 + sy; ++j)
                for (int i = x0; i < x0 + sx; ++i) texel(i, j, out.at(i, j), sample, acc);
            return;
        }
        for (int j = 0; j < sy; ++j) {
            // The fit along the row's centre and quarter lines (the tap rows of one- and
            // two-row tap grids), and its v-derivative along the centre line, shared by
            // the row's texels.
            const double v = (j + 0.5) / sy;
            const RowCurve common[3] = {fit.row(v), fit.row((j + 0.25) / sy),
                                        fit.row((j + 0.75) / sy)};
            const RowCurve dv = fit.rowDerivative(v);
            for (int i = 0; i < sx; ++i) {
                float* o = out.at(x0 + i, y0 + j);
                const Fast f = fastTexel(x0 + i, y0 + j, fit, common, dv, o);
                if (f == Fast::Bent && (sx > 1 || sy > 1))
                    // The cell's fit is too coarse for this texel's own footprint (near a
                    // lat-long pole): a fit over the texel alone costs 13 exact points
                    // instead of one per tap.
                    cell(out, x0 + i, y0 + j, 1, 1, sample, acc);
                else if (f != Fast::Done)
                    texel(x0 + i, y0 + j, o, sample, acc);
            }
        }
    }

    // The fast path of the area filter, for texel (i, j) of a cell whose map into the
    // source is the biquadratic `fit` to within `bound` source pixels. The texel's
    // footprint comes from its corners c00..c11 (interpolated), the taps are placed on the
    // fit itself (a texel's image is curved: the chord of a 13-pixel footprint along a
    // disc's rim misses its arc by 0.2 pixel), weighted by the fit's area element, and the
    // source is read directly at the chosen level. Returns Bent (nothing written) where the
    // bound exceeds bendTolerance, and Exact where the taps leave one source chart's
    // interior (seams, wraps, rims) or the texel lies partly outside the valid region.
    // `common` holds the fit along the texel row's centre line and its quarter lines.
    enum class Fast { Done, Bent, Exact };
    Fast fastTexel(int i, int j, const CellFit& fit, const RowCurve* common, const RowCurve& dv,
                   float* o) const {
        if (!fit.wholeInside && to_.texelPartial(i, j)) return Fast::Exact;
        // The footprint: the fit's derivatives at the texel centre, per output pixel.
        const double isx = 1.0 / fit.sx, isy = 1.0 / fit.sy;
        const double uc = (i - fit.x0 + 0.5) * isx;
        const RowCurve& rc = common[0];
        const double ex = (rc.x[1] + 2 * uc * rc.x[2]) * isx;
        const double exy = (rc.y[1] + 2 * uc * rc.y[2]) * isx;
        const double ey = (dv.x[0] + uc * (dv.x[1] + uc * dv.x[2])) * isy;
        const double eyy = (dv.y[0] + uc * (dv.y[1] + uc * dv.y[2])) * isy;
        const double a = std::sqrt(ex * ex + exy * exy), b = std::sqrt(ey * ey + eyy * eyy);
        int level = 0, n = 1, m = 1;  // bilinear: one tap at the centre, level 0
        if (opt_.filter == Filter::Area)
            chooser_.choose(
                a, b,
                [&] {
                    Vec3 d;
                    Jacobian jo;
                    if (!to_.directionAndJacobian({i + 0.5, j + 0.5}, &d, &jo))
                        return std::pair<double, double>(0.0, 0.0);
                    return detail::directionExtents(from_, d, jo);
                },
                1, &level, &n, &m);
        if (level > 0 && !scaledLevels_) return Fast::Exact;
        if (fit.bound > bendTolerance(std::min(a, b), 1 << level)) return Fast::Bent;
        const double inv = 1.0 / (1 << level);
        // Tap positions (level pixels) and weights: the fit along each tap row, then at
        // each tap's u. Area-filter taps: the centres of an n x m grid over the texel.
        struct Tap {
            double x, y, w;
        };
        Tap taps[kMaxTaps];
        double xmin = HUGE_VAL, xmax = -HUGE_VAL, ymin = HUGE_VAL, ymax = -HUGE_VAL;
        double wmin = HUGE_VAL;
        Tap* t = taps;
        const double du = 1.0 / (n * fit.sx), u0 = (i - fit.x0) / double(fit.sx) + 0.5 * du;
        for (int r = 0; r < m; ++r) {
            RowCurve other;
            const RowCurve* rc = m == 1 ? &common[0] : m == 2 ? &common[1 + r] : &other;
            if (m > 2) other = fit.row((j - fit.y0 + (r + 0.5) / m) / fit.sy);
            for (int s = 0; s < n; ++s, ++t) {
                const double u = u0 + s * du;
                t->x = (rc->x[0] + u * (rc->x[1] + u * rc->x[2])) * inv;
                t->y = (rc->y[0] + u * (rc->y[1] + u * rc->y[2])) * inv;
                t->w = rc->w[0] + u * (rc->w[1] + u * rc->w[2]);
                xmin = std::min(xmin, t->x), xmax = std::max(xmax, t->x);
                ymin = std::min(ymin, t->y), ymax = std::max(ymax, t->y);
                wmin = std::min(wmin, t->w);
            }
        }
        if (!(wmin > 0)) return Fast::Exact;  // the fitted area element must stay a weight
        // Every tap's bilinear footprint must lie in interior blocks of one chart: known
        // for the whole cell at this level, or checked on the taps' own box.
        // (The cell's box is checked against the taps themselves: it only saves work.)
        signed char& known = fit.interior[level];
        if (known < 0)
            known =
                interiorBox(level, fit.xmin * inv, fit.xmax * inv, fit.ymin * inv, fit.ymax * inv);
        const bool inCell = known && xmin >= fit.xmin * inv && xmax <= fit.xmax * inv &&
                            ymin >= fit.ymin * inv && ymax <= fit.ymax * inv;
        if (!inCell && !interiorBox(level, xmin, xmax, ymin, ymax)) return Fast::Exact;
        if (n == 1 && m == 1) {
            pyr_.bilinearInterior(level, {taps[0].x, taps[0].y}, o);
            return Fast::Done;
        }
        if (nc_ == 3)
            sumTaps<3>(taps, t, level, o);
        else
            sumTaps<0>(taps, t, level, o);
        return Fast::Done;
    }

    // True when every position in [xmin, xmax] x [ymin, ymax] (level pixels) reads blocks
    // of level `level` that are interior and in one chart. Valid regions are convex within
    // a chart (faces, discs, squares), so the four extreme blocks being interior and in one
    // chart covers the ones between. (Below 0.5 no block is interior; above it truncation
    // is floor.)
    bool interiorBox(int level, double xmin, double xmax, double ymin, double ymax) const {
        if (!(xmin >= 0.5 && ymin >= 0.5)) return false;
        const Layout& L = pyr_.layout(level);
        if (!(xmax < L.width() && ymax < L.height())) return false;
        const int i0 = static_cast<int>(xmin - 0.5), i1 = static_cast<int>(xmax - 0.5);
        const int j0 = static_cast<int>(ymin - 0.5), j1 = static_cast<int>(ymax - 0.5);
        if (!L.blockInterior(i0, j0) || !L.blockInterior(i1, j0) || !L.blockInterior(i0, j1) ||
            !L.blockInterior(i1, j1))
            return false;
        const int ch = L.chart({i0 + 0.5, j0 + 0.5});
        return L.chart({i1 + 1.5, j0 + 0.5}) == ch && L.chart({i0 + 0.5, j1 + 1.5}) == ch &&
               L.chart({i1 + 1.5, j1 + 1.5}) == ch;
    }

    // The weighted mean of the level's bilinear reconstruction at taps [begin, end). NC > 0
    // fixes the channel count at compile time (RGB), so that the sums stay in registers.
    template <int NC, typename Tap>
    void sumTaps(const Tap* begin, const Tap* end, int level, float* o) const {
        const int nc = NC > 0 ? NC : nc_;
        constexpr int kStack = NC > 0 ? NC : 1;
        double fixedSum[kStack] = {};
        float fixedSample[kStack];
        std::vector<double> dynSum(NC > 0 ? 0 : nc, 0.0);
        std::vector<float> dynSample(NC > 0 ? 0 : nc);
        double* sum = NC > 0 ? fixedSum : dynSum.data();
        float* sample = NC > 0 ? fixedSample : dynSample.data();
        double wsum = 0;
        for (const Tap* t = begin; t != end; ++t) {
            pyr_.bilinearInterior(level, {t->x, t->y}, sample);
            for (int k = 0; k < nc; ++k) sum[k] += t->w * sample[k];
            wsum += t->w;
        }
        const double iw = 1.0 / wsum;
        for (int k = 0; k < nc; ++k) o[k] = static_cast<float>(sum[k] * iw);
    }

    // The exact path: the centre's direction and Jacobians, taps evaluated through the
    // output layout and looked up by direction (across every seam).
    void texel(int i, int j, float* o, float* sample, double* acc) const {
        Vec2 c{i + 0.5, j + 0.5};
        Vec3 d;
        Jacobian jo;
        int minTaps = 1;
        if (filtered_ && to_.texelPartial(i, j)) minTaps = 4;
        for (int k = 0; k < nc_; ++k) o[k] = 0.0f;
        if (!(filtered_ && !to_.singularRim() ? to_.directionAndJacobian(c, &d, &jo)
                                              : to_.direction(c, &d))) {
            // A rim texel whose centre is outside the valid region still covers part
            // of it (its solid angle is that part): integrate over the part inside.
            if (!filtered_ || !(to_.texelSolidAngle(i, j) > 0)) return;  // stays 0
            c = to_.nearestValid(c);
            if (!to_.direction(c, &d)) return;
            jo = to_.jacobian(c);
            minTaps = 4;
        }
        if (opt_.filter == Filter::Nearest) {
            pyr_.nearest(d, o);
            return;
        }
        if (opt_.filter == Filter::Bilinear) {
            pyr_.bilinear(0, d, o);
            return;
        }
        // Where the output's derivative diverges (the mirror ball's rim) a texel is far
        // larger than the derivative at its centre says: use chords across it.
        const Vec2 mid{i + 0.5, j + 0.5};  // c may have moved to the valid part
        Jacobian chords;
        if (to_.singularRim()) {
            const int ch = to_.chart(c);
            chords = {to_.extendedDirection({mid.x + 0.5, mid.y}, ch) -
                          to_.extendedDirection({mid.x - 0.5, mid.y}, ch),
                      to_.extendedDirection({mid.x, mid.y + 0.5}, ch) -
                          to_.extendedDirection({mid.x, mid.y - 0.5}, ch)};
        } else {
            chords = jo;
        }
        double a, b;
        footprint(from_.jacobianAt(d), chords, &a, &b);
        if (std::max(a, b) > 8) secantFootprint(from_, d, chords, &a, &b);
        int level, n, m;
        chooser_.choose(
            a, b, [&] { return detail::directionExtents(from_, d, chords); }, minTaps, &level, &n,
            &m);
        if (n == 1 && m == 1 && opt_.filter == Filter::Area) {
            pyr_.bilinear(level, d, o);
            return;
        }
        const int chart = to_.chart(mid);
        std::fill(acc, acc + nc_, 0.0);
        double wsum = 0;
        for (const FilterTap& t : taps_[(m - 1) * cap_ + (n - 1)]) {
            Vec3 td;
            const double w = t.weight * to_.tap({mid.x + t.dx, mid.y + t.dy}, chart, &td);
            if (!(w > 0)) continue;
            pyr_.bilinear(level, td, sample);
            for (int k = 0; k < nc_; ++k) acc[k] += w * sample[k];
            wsum += w;
        }
        if (wsum > 0) {
            for (int k = 0; k < nc_; ++k) o[k] = static_cast<float>(acc[k] / wsum);
        } else {
            pyr_.bilinear(level, d, o);
        }
    }

    const Layout& from_;
    const Layout& to_;
    const ResampleOptions& opt_;
    const int nc_;
    const bool filtered_, interpolated_, scaledLevels_;
    Pyramid pyr_;
    const int cap_, maxLevel_;
    const detail::LevelChooser chooser_;
    std::vector<std::vector<FilterTap>> taps_;
};

// ---------------------------------------------------------------------------------------
// The exact area filter, for minification. Conservative remapping as climate models regrid
// between lat-long and cubed-sphere grids (Jones 1999; Ullrich & Taylor 2015): the source
// is piecewise constant, its texels are the data, and output texel o receives
//     L_o = sum_s L_s A(o n s) / Omega_o,
// A(o n s) the solid angle of the overlap of o and source texel s. It is computed by
// scattering: each source texel's exact solid angle Omega_s is split among the output
// texels its image covers, so one texel's overlaps sum to Omega_s by construction and the
// flux sum_o L_o Omega_o equals sum_s L_s Omega_s to rounding, for every pair of layouts.
//
// The split. When minifying, a source texel is smaller than an output texel, and its image
// in the output is the quadrilateral of its mapped corners to within its edges' sagitta
// (about 1e-5 of a texel at 8x). The quadrilateral is clipped against the output's texel
// grid and each piece weighted by its area times the output's area element (solid angle
// per pixel^2), linear over the output texel; the pieces of one texel are then scaled to
// sum to Omega_s. Most source texels lie inside one output texel and go to it whole.
//   - A texel straddling an output chart edge (a cube face edge) is clipped in each chart's
//     continued coordinates (Layout::extendedPosition: a face's gnomonic plane, where the
//     edge is a straight line), so both faces receive their exact parts.
//   - Across the lat-long seam its corners are unwrapped by the image width.
//   - Elsewhere (lat-long poles, disc rims, octahedral folds, the paraboloid's equator, or
//     a texel larger than two output texels) it is split into 2x2 sub-texels, recursively,
//     whose shares are their solid angles in the source (area element at their centres);
//     a sub-texel still unresolved at the last level goes whole to the output texel holding
//     its centre. These are the only approximations, and they move solid angle between
//     neighbouring output texels, never lose it.
//   - Source texels partly outside their valid region (disc rims, edge-sampled borders)
//     start as 8x8 sub-texels, of which those whose centre is valid carry the share.
// Sums are fixed-point (int64 per channel, scaled to the map's largest value), so the
// result does not depend on the thread count or the order of the additions.

// Most sub-texel levels below a source texel (64x64 sub-texels).
constexpr int kMaxDepth = 6;
// A quadrilateral spanning more output pixels than this is split first: its chords would
// miss its curved edges by more than the filter's accuracy allows.
constexpr double kMaxQuadExtent = 2.0;
// Largest distance (output pixels) between a square's mapped centre and its
// quadrilateral's: about the sagitta of its edges. Misplaced area is about this times the
// edge length, so 1e-3 keeps a 1:1 texel's shares within about 1e-3 of their overlaps.
constexpr double kMaxBow = 1e-3;

// A small polygon in pixels: a texel's image with up to 16 points per edge (the gather's
// footprints), and one more vertex per clip line (the chart rectangle, the cell). Plain
// data: declared uninitialized, copied by its n points only.
struct Polygon {
    static constexpr int kMax = 80;
    struct Point {
        double x, y;
    };
    int n;
    Point v[kMax];
    // Its bounding box {x0, y0, x1, y1} (n >= 1).
    std::array<double, 4> bounds() const {
        std::array<double, 4> b = {v[0].x, v[0].y, v[0].x, v[0].y};
        for (int k = 1; k < n; ++k)
            b[0] = std::min(b[0], v[k].x), b[1] = std::min(b[1], v[k].y),
            b[2] = std::max(b[2], v[k].x), b[3] = std::max(b[3], v[k].y);
        return b;
    }
    void copy(const Polygon& o) {
        n = o.n;
        std::copy(o.v, o.v + o.n, v);
    }
};

// The part of `in` on one side of the line x = a (axis 0) or y = a (axis 1): keepBelow
// keeps coordinate <= a (Sutherland-Hodgman against one axis-aligned line).
void clipAxis(const Polygon& in, int axis, double a, bool keepBelow, Polygon* out) {
    int n = 0;
    for (int k = 0; k < in.n; ++k) {
        const Polygon::Point p = in.v[k], q = in.v[k + 1 == in.n ? 0 : k + 1];
        const double cp = axis == 0 ? p.x : p.y, cq = axis == 0 ? q.x : q.y;
        const bool pi = keepBelow ? cp <= a : cp >= a, qi = keepBelow ? cq <= a : cq >= a;
        if (pi && n < Polygon::kMax) out->v[n++] = p;
        if (pi != qi && n < Polygon::kMax) {
            const double t = (a - cp) / (cq - cp);
            Polygon::Point x{p.x + t * (q.x - p.x), p.y + t * (q.y - p.y)};
            (axis == 0 ? x.x : x.y) = a;
            out->v[n++] = x;
        }
    }
    out->n = n;
}

// Area and centroid (shoelace).
double polygonArea(const Polygon& p, Vec2* centroid) {
    double a = 0, cx = 0, cy = 0;
    for (int k = 0; k < p.n; ++k) {
        const Polygon::Point s = p.v[k], t = p.v[k + 1 == p.n ? 0 : k + 1];
        const double c = s.x * t.y - t.x * s.y;
        a += c, cx += (s.x + t.x) * c, cy += (s.y + t.y) * c;
    }
    if (a == 0) return 0;
    *centroid = {cx / (3 * a), cy / (3 * a)};
    return std::abs(0.5 * a);
}

// A polygon's area moments: the integrals of 1, x, y, x^2, xy, y^2, y^3 and y^4 over it,
// about some origin (the y powers for densities of y alone, the lat-long's). Additive over
// pieces, so a piece's can be found by difference.
// w: the polygon's exact solid angle where the grid gives it (TexelGrid::flat), else 0.
struct Moments {
    double a = 0, x = 0, y = 0, xx = 0, xy = 0, yy = 0, y3 = 0, y4 = 0, w = 0;
    Moments operator-(const Moments& o) const {
        return {a - o.a,   x - o.x,   y - o.y,   xx - o.xx, xy - o.xy,
                yy - o.yy, y3 - o.y3, y4 - o.y4, w - o.w};
    }
    Moments operator+(const Moments& o) const {
        return {a + o.a,   x + o.x,   y + o.y,   xx + o.xx, xy + o.xy,
                yy + o.yy, y3 + o.y3, y4 + o.y4, w + o.w};
    }
    // The same moments about the point (cx, cy) of the current frame.
    Moments about(double cx, double cy) const {
        const double c2 = cy * cy;
        return {a,
                x - cx * a,
                y - cy * a,
                xx - 2 * cx * x + cx * cx * a,
                xy - cx * y - cy * x + cx * cy * a,
                yy - 2 * cy * y + c2 * a,
                y3 - 3 * cy * yy + 3 * c2 * y - c2 * cy * a,
                y4 - 4 * cy * y3 + 6 * c2 * yy - 4 * c2 * cy * y + c2 * c2 * a,
                w};
    }
};

// Moments of p in the frame whose origin is (ox, oy), orientation-independent (Green's
// theorem over each edge, the polygon-moment formulas of Steger 1996).
Moments polygonMoments(const Polygon& p, double ox, double oy) {
    Moments m;
    for (int k = 0; k < p.n; ++k) {
        const Polygon::Point s0 = p.v[k], t0 = p.v[k + 1 == p.n ? 0 : k + 1];
        const double sx = s0.x - ox, sy = s0.y - oy, tx = t0.x - ox, ty = t0.y - oy;
        const double c = sx * ty - tx * sy;
        m.a += c, m.x += (sx + tx) * c, m.y += (sy + ty) * c;
        m.xx += (sx * sx + sx * tx + tx * tx) * c, m.yy += (sy * sy + sy * ty + ty * ty) * c;
        m.xy += (2 * sx * sy + sx * ty + tx * sy + 2 * tx * ty) * c;
        // int y^n dA = -sum (tx - sx) / ((n + 1)(n + 2)) sum_k ty^k sy^(n + 1 - k)
        const double s2 = sy * sy, t2 = ty * ty, dx = tx - sx;
        const double p4 = s2 * s2 + sy * s2 * ty + s2 * t2 + sy * ty * t2 + t2 * t2;
        m.y3 -= dx * p4, m.y4 -= dx * (p4 * ty + s2 * s2 * sy);
    }
    const double sign = m.a < 0 ? -1.0 : 1.0;
    m.a *= 0.5 * sign, m.x *= sign / 6, m.y *= sign / 6;
    m.xx *= sign / 12, m.yy *= sign / 12, m.xy *= sign / 24;
    m.y3 *= sign / 20, m.y4 *= sign / 30;
    return m;
}

// A grid point of one layout seen in the other: its direction, its position in the grid
// being clipped against, and the texel holding that position (-1 outside the image).
struct Vertex {
    Vec3 d;
    Vec2 p;
    long long cell = -1;
};

// The texel grid of one layout, against which the exact area filter clips the images of
// the other layout's texels: the output's grid when scattering source texels, the source's
// when gathering output texels. Polygons are in its pixel coordinates.
class TexelGrid {
  public:
    // exactPieces: pieces carry their exact solid angle where the grid is flat (the gather's
    // source grid; the scatter weights its pieces by the output's own density model).
    TexelGrid(const Layout& L, bool exactPieces) : L_(L), w_(L.width()), h_(L.height()) {
        const LayoutKind k = L.spec().kind;
        periodicX_ = k == LayoutKind::LatLong && !L.spec().edgeSampled();
        multiChart_ = k == LayoutKind::Cube || k == LayoutKind::Paraboloid;
        double rect[4];
        hasRects_ = L.chartRect(0, &rect[0], &rect[1], &rect[2], &rect[3]);
        // (Cube faces of 128 px or more take the quadratic density model instead, exact to
        // 1e-6 there even magnified, and 1.5x faster.)
        flat_ = exactPieces && ((k == LayoutKind::Cube && hasRects_ && rect[2] - rect[0] < 128) ||
                                k == LayoutKind::Octahedral);
        octahedral_ = k == LayoutKind::Octahedral;
        folded_ = octahedral_ || k == LayoutKind::EqualAreaOctahedral;
        // A light probe under 256 px, whose texels subtend more than 1.4 degrees: its area
        // element, pi sin(pi r) / r, falls to 0 at the rim faster than a texel's quadratic
        // model follows (constants 8e-5 off at 16 px, 1.1e-6 at 64), so its pieces are
        // integrated (quadratureSolidAngle).
        quadrature_ = exactPieces && k == LayoutKind::Angular && L.spec().size() < 256;
    }

    // True when straight lines of this grid's pixels are great-circle arcs within each
    // flat region (a cube's faces; the octahedral square's eight triangles, between its
    // fold lines u = 0, v = 0 and |u| + |v| = 1) and the clipped pieces carry their exact
    // solid angle (Moments::w): that of the spherical polygons through their vertices'
    // directions, region by region.
    bool flat() const { return flat_; }
    // True when the clipped pieces carry their solid angle (Moments::w): exact on a flat
    // grid, else by quadrature.
    bool exactPieces() const { return flat_ || quadrature_; }

    // True when the path a -> m -> b of source positions crosses a fold of an octahedral
    // square (strictly: touching one is not crossing it), where a footprint's edge has a
    // kink that no parabola through three of its points follows.
    bool crossesFold(Vec2 a, Vec2 m, Vec2 b) const {
        if (!folded_) return false;
        const double k = 2.0 / w_;
        const Vec2 q[3] = {
            {k * a.x - 1, k * a.y - 1}, {k * m.x - 1, k * m.y - 1}, {k * b.x - 1, k * b.y - 1}};
        auto changes = [&](auto f) {
            bool neg = false, pos = false;
            for (const Vec2& p : q) {
                const double v = f(p);
                neg = neg || v < -1e-9, pos = pos || v > 1e-9;
            }
            return neg && pos;
        };
        return changes([](Vec2 p) { return p.x; }) || changes([](Vec2 p) { return p.y; }) ||
               changes([](Vec2 p) { return std::abs(p.x) + std::abs(p.y) - 1; });
    }

    const Layout& layout() const { return L_; }
    int width() const { return w_; }
    int height() const { return h_; }
    bool periodicX() const { return periodicX_; }
    bool multiChart() const { return multiChart_; }

    // Direction d as a vertex of this grid (lookupPosition: 1e-4 texel at 16K).
    Vertex vertexAt(Vec3 d) const {
        Vertex v;
        v.d = d;
        v.p = L_.lookupPosition(d);
        // Positions are never negative: truncation is floor (std::floor is a call without SSE4.1).
        if (v.p.x >= 0 && v.p.y >= 0) {
            const int ix = static_cast<int>(v.p.x), iy = static_cast<int>(v.p.y);
            if (ix < w_ && iy < h_) v.cell = static_cast<long long>(iy) * w_ + ix;
        }
        return v;
    }

    // Clips the polygon c[0..n) (n <= 64) against the grid: emit(i, j, chart, moments) for
    // each piece, its Moments about the centre of texel (i, j) (unwrapped across the
    // lat-long seam). False, with nothing emitted, when the polygon cannot be
    // clipped as it is: it crosses a chart edge without continued coordinates, spans more
    // than maxExtent pixels, or winds around a lat-long pole (unless `caps`: then it is
    // the cap between its outline and the pole's line, y = 0 or y = h).
    // *orientation (when given) is the sign of the polygon's signed area, as clipped.
    template <typename Emit>
    bool clip(const Vertex* c, int n, const Emit& emit, double maxExtent = kMaxQuadExtent,
              bool caps = false, double* orientation = nullptr) const {
        if (n < 3) return false;
        const int ch = multiChart_ ? L_.chart(c[0].p) : 0;
        bool oneChart = ch >= 0;
        for (int k = 1; k < n && multiChart_; ++k) oneChart = oneChart && L_.chart(c[k].p) == ch;
        Polygon q;
        q.n = n;
        for (int k = 0; k < n; ++k) q.v[k] = {c[k].p.x, c[k].p.y};
        if (oneChart) {
            if (periodicX_) {
                // Unwrapped point to point; the closing edge tells whether it winds around.
                for (int k = 1; k < n; ++k) q.v[k].x = unwrap(q.v[k].x, q.v[k - 1].x);
                const double winding = unwrap(q.v[0].x, q.v[n - 1].x) - q.v[0].x;
                if (std::abs(winding) > 0.5 * w_) {
                    if (!caps || n + 3 > Polygon::kMax) return false;
                    double my = 0;
                    for (int k = 0; k < n; ++k) my += q.v[k].y;
                    const double pole = my < 0.5 * n * h_ ? 0.0 : double(h_);
                    const double x0 = q.v[0].x;
                    q.v[q.n++] = {x0 + winding, q.v[0].y};
                    q.v[q.n++] = {x0 + winding, pole};
                    q.v[q.n++] = {x0, pole};
                    if (orientation) *orientation = signedArea(q) < 0 ? -1.0 : 1.0;
                    clipToCells(q, ch, nullptr, emit);
                    return true;
                }
            }
            if (!small(q, maxExtent)) return false;
            if (orientation) *orientation = signedArea(q) < 0 ? -1.0 : 1.0;
            clipToCells(q, ch, nullptr, emit);
            return true;
        }
        if (!hasRects_) return false;
        // Each chart holding a vertex, and each other chart in whose continued coordinates
        // every vertex lies (a polygon around a cube's corner can hold part of a face
        // without a vertex in it): the polygon in its continued coordinates, clipped to its
        // rectangle (all of them checked before any is emitted).
        int seen[8], ns = 0;
        for (int k = 0; k < n && ns < 8; ++k) {
            const int f = L_.chart(c[k].p);
            if (f < 0 || std::find(seen, seen + ns, f) != seen + ns) continue;
            seen[ns++] = f;
        }
        Polygon e[8];
        double rect[8][4];
        for (int s = 0; s < ns; ++s) {
            e[s].n = n;
            for (int k = 0; k < n; ++k) {
                Vec2 p;
                if (!L_.extendedPosition(c[k].d, seen[s], &p)) return false;
                e[s].v[k] = {p.x, p.y};
            }
            double* r = rect[s];
            if (!small(e[s], maxExtent) || !L_.chartRect(seen[s], &r[0], &r[1], &r[2], &r[3]))
                return false;
        }
        const int withVertices = ns;
        for (int f = 0; f < 8 && ns < 8; ++f) {
            double* r = rect[ns];
            if (!L_.chartRect(f, &r[0], &r[1], &r[2], &r[3])) break;
            if (std::find(seen, seen + withVertices, f) != seen + withVertices) continue;
            Polygon& q = e[ns];
            bool all = true;
            for (int k = 0; k < n && all; ++k) {
                Vec2 p;
                all = L_.extendedPosition(c[k].d, f, &p);
                q.v[k] = {p.x, p.y};
            }
            if (!all) continue;
            q.n = n;
            const std::array<double, 4> b = q.bounds();
            if (b[2] <= r[0] || b[0] >= r[2] || b[3] <= r[1] || b[1] >= r[3]) continue;
            if (!small(q, maxExtent)) return false;
            seen[ns++] = f;
        }
        if (ns == 0) return false;
        if (orientation) *orientation = signedArea(e[0]) < 0 ? -1.0 : 1.0;
        for (int s = 0; s < ns; ++s) clipToCells(e[s], seen[s], rect[s], emit);
        return true;
    }

    static double signedArea(const Polygon& q) {
        double a = 0;
        for (int k = 0; k < q.n; ++k) {
            const Polygon::Point s = q.v[k], t = q.v[k + 1 == q.n ? 0 : k + 1];
            a += s.x * t.y - t.x * s.y;
        }
        return 0.5 * a;
    }

    // x shifted by a multiple of the width to lie within half a width of `near` (lat-long).
    double unwrap(double x, double near) const {
        if (x - near > 0.5 * w_) return x - w_;
        if (near - x > 0.5 * w_) return x + w_;
        return x;
    }

    // True when centre m is within kMaxBow of the corners' mean (unwrapped across the
    // lat-long seam; a quadrilateral around a pole is not straight).
    // Corners in another chart than the centre's are taken in its continued coordinates.
    bool straight(const Vertex* c, const Vertex& m) const {
        const int ch = L_.chart(m.p);
        double sx = 0, sy = 0;
        for (int k = 0; k < 4; ++k) {
            Vec2 p = c[k].p;
            if (L_.chart(p) != ch && !(hasRects_ && L_.extendedPosition(c[k].d, ch, &p)))
                return false;
            if (periodicX_ && p.x - m.p.x > 0.5 * w_) p.x -= w_;
            if (periodicX_ && m.p.x - p.x > 0.5 * w_) p.x += w_;
            sx += p.x, sy += p.y;
        }
        return std::hypot(0.25 * sx - m.p.x, 0.25 * sy - m.p.y) <= kMaxBow;
    }

    // All four corners within 1/16 pixel of each other.
    static bool tiny(const Vertex* c) {
        double x0 = c[0].p.x, x1 = x0, y0 = c[0].p.y, y1 = y0;
        for (int k = 1; k < 4; ++k)
            x0 = std::min(x0, c[k].p.x), x1 = std::max(x1, c[k].p.x), y0 = std::min(y0, c[k].p.y),
            y1 = std::max(y1, c[k].p.y);
        return x1 - x0 <= 0.0625 && y1 - y0 <= 0.0625;
    }

    static bool small(const Polygon& q, double maxExtent = kMaxQuadExtent) {
        const std::array<double, 4> b = q.bounds();
        return b[2] - b[0] <= maxExtent && b[3] - b[1] <= maxExtent;
    }

    // The pieces of polygon q (chart ch) in each texel, within rect {x0, y0, x1, y1} when
    // given. Strips of columns, then cells of each strip.
    template <typename Emit>
    void clipToCells(const Polygon& q0, int ch, const double* rect, const Emit& emit) const {
        Polygon buf[3];
        const Polygon* q = &q0;
        if (rect) {
            clipAxis(q0, 0, rect[0], false, &buf[1]), clipAxis(buf[1], 0, rect[2], true, &buf[0]);
            clipAxis(buf[0], 1, rect[1], false, &buf[1]),
                clipAxis(buf[1], 1, rect[3], true, &buf[0]);
            q = &buf[0];
            if (q->n < 3) return;
        }
        const std::array<double, 4> b = q->bounds();
        const int ix0 = static_cast<int>(std::floor(b[0])),
                  ix1 = static_cast<int>(std::floor(b[2]));
        const int iy0 = static_cast<int>(std::floor(b[1])),
                  iy1 = static_cast<int>(std::floor(b[3]));
        // Moments are taken about (ix0, iy0), so that the coordinates stay small.
        const double ox = ix0, oy = iy0;
        auto moments = [&](const Polygon& p) {
            if (p.n < 3) return Moments{};
            Moments m = polygonMoments(p, ox, oy);
            if (flat_) m.w = flatSolidAngle(p, ch);
            if (quadrature_) m.w = quadratureSolidAngle(p);
            return m;
        };
        auto piece = [&](int ix, int iy, const Moments& m) {
            if (!(m.a > 0) || iy < 0 || iy >= h_) return;
            const int cx = periodicX_ ? ((ix % w_) + w_) % w_ : ix;
            if (cx < 0 || cx >= w_) return;
            emit(cx, iy, ch, m.about(ix + 0.5 - ox, iy + 0.5 - oy));
        };
        if (ix1 - ix0 + iy1 - iy0 == 1) {
            // One grid line through the polygon (most texels a seam of the output grid
            // crosses): the part below it, and the rest by difference.
            const int axis = ix1 > ix0 ? 0 : 1;
            clipAxis(*q, axis, axis == 0 ? ix1 : iy1, true, &buf[1]);
            const Moments all = moments(*q), lo = moments(buf[1]), hi = all - lo;
            piece(ix0, iy0, lo);
            if (hi.a > 1e-12 * all.a) piece(ix1, iy1, hi);
            return;
        }
        if (ix1 == ix0 + 1 && iy1 == iy0 + 1) {
            // One line each way (most footprints at 1:1): the left part, the top part and
            // their common part, the other three cells by difference of area moments.
            Polygon corner;
            clipAxis(*q, 0, ix1, true, &buf[1]);
            clipAxis(*q, 1, iy1, true, &buf[2]);
            clipAxis(buf[1], 1, iy1, true, &corner);
            const Moments all = moments(*q), left = moments(buf[1]), top = moments(buf[2]),
                          tl = moments(corner);
            const Moments cells[4] = {tl, top - tl, left - tl, all - left - top + tl};
            for (int k = 0; k < 4; ++k)
                if (cells[k].a > 1e-12 * all.a) piece(ix0 + (k & 1), iy0 + (k >> 1), cells[k]);
            return;
        }
        const Polygon* rest = q;
        Polygon* spare = &buf[1];
        for (int ix = ix0; ix <= ix1 && rest->n >= 3; ++ix) {
            const Polygon* col = rest;
            if (ix < ix1) {
                clipAxis(*rest, 0, ix + 1.0, true, &buf[2]);
                clipAxis(*rest, 0, ix + 1.0, false, spare);
                // (the strip's rest moves to the buffer not being read)
                Polygon* next = spare == &buf[1] ? &buf[0] : &buf[1];
                rest = spare, spare = next;
                col = &buf[2];
            }
            Polygon cellBuf, rowBuf[2];
            const Polygon* colRest = col;
            for (int iy = iy0; iy <= iy1 && colRest->n >= 3; ++iy) {
                const Polygon* cell = colRest;
                if (iy < iy1) {
                    Polygon* next = colRest == &rowBuf[0] ? &rowBuf[1] : &rowBuf[0];
                    clipAxis(*colRest, 1, iy + 1.0, true, &cellBuf);
                    clipAxis(*colRest, 1, iy + 1.0, false, next);
                    colRest = next;
                    cell = &cellBuf;
                }
                if (cell->n < 3) continue;
                piece(ix, iy, moments(*cell));
            }
        }
    }

  private:
    // The exact solid angle of polygon p (chart ch) of a flat grid.
    double flatSolidAngle(const Polygon& p, int ch) const {
        if (!octahedral_) return regionSolidAngle(p, ch);
        // Split along the fold lines: the quadrants, then each quadrant's diagonal.
        const double c = 0.5 * w_;
        Polygon half, quad, part;
        double total = 0;
        for (int sx = 0; sx < 2; ++sx) {
            clipAxis(p, 0, c, sx == 0, &half);
            if (half.n < 3) continue;
            for (int sy = 0; sy < 2; ++sy) {
                clipAxis(half, 1, c, sy == 0, &quad);
                if (quad.n < 3) continue;
                // The diagonal |x - c| + |y - c| = c: ax x + ay y = d with the quadrant's
                // signs; the inner triangle is ax x + ay y <= d.
                const double ax = sx == 0 ? -1 : 1, ay = sy == 0 ? -1 : 1;
                const double d = c + ax * c + ay * c;
                for (int side = 0; side < 2; ++side) {
                    const double f = side == 0 ? 1 : -1;
                    clipLine(quad, f * ax, f * ay, f * d, &part);
                    if (part.n >= 3) total += regionSolidAngle(part, 0);
                }
            }
        }
        return total;
    }

    // The integral of the area element over polygon p (one chart): a fan of triangles from
    // its first vertex (signed, so any simple polygon), each by Dunavant's 7-point rule of
    // degree 5 (1985).
    double quadratureSolidAngle(const Polygon& p) const {
        static constexpr double kW[3] = {0.225, 0.132394152788506, 0.125939180544827};
        static constexpr double kA[3] = {1.0 / 3, 0.059715871789770, 0.797426985353087};
        static constexpr double kB[3] = {1.0 / 3, 0.470142064105115, 0.101286507323456};
        const Polygon::Point o = p.v[0];
        double total = 0;
        for (int k = 1; k + 1 < p.n; ++k) {
            const Polygon::Point b = p.v[k], c = p.v[k + 1];
            const double area = 0.5 * ((b.x - o.x) * (c.y - o.y) - (c.x - o.x) * (b.y - o.y));
            auto at = [&](double l0, double l1, double l2) {
                return L_.areaElement(
                    {l0 * o.x + l1 * b.x + l2 * c.x, l0 * o.y + l1 * b.y + l2 * c.y});
            };
            double sum = kW[0] * at(kA[0], kB[0], kB[0]);
            for (int r = 1; r < 3; ++r)
                sum += kW[r] * (at(kA[r], kB[r], kB[r]) + at(kB[r], kA[r], kB[r]) +
                                at(kB[r], kB[r], kA[r]));
            total += area * sum;
        }
        return std::abs(total);
    }

    // The solid angle of polygon p lying within one flat region of chart ch.
    double regionSolidAngle(const Polygon& p, int ch) const {
        Vec3 d[Polygon::kMax];
        for (int k = 0; k < p.n; ++k)
            d[k] = normalize(L_.extendedDirection({p.v[k].x, p.v[k].y}, ch));
        return detail::sphericalPolygonArea(d, p.n);
    }

    // The part of `in` where ax x + ay y <= d (Sutherland-Hodgman).
    static void clipLine(const Polygon& in, double ax, double ay, double d, Polygon* out) {
        int n = 0;
        for (int k = 0; k < in.n; ++k) {
            const Polygon::Point p = in.v[k], q = in.v[k + 1 == in.n ? 0 : k + 1];
            const double fp = ax * p.x + ay * p.y - d, fq = ax * q.x + ay * q.y - d;
            if (fp <= 0 && n < Polygon::kMax) out->v[n++] = p;
            if (((fp < 0 && fq > 0) || (fp > 0 && fq < 0)) && n < Polygon::kMax) {
                const double t = fp / (fp - fq);
                out->v[n++] = {p.x + t * (q.x - p.x), p.y + t * (q.y - p.y)};
            }
        }
        out->n = n;
    }

    const Layout& L_;
    const int w_, h_;
    bool periodicX_ = false, multiChart_ = false, hasRects_ = false;
    bool flat_ = false, octahedral_ = false, folded_ = false, quadrature_ = false;
};

// A symmetry shared by two texel grids: a rotation or reflection M of the sphere (one of
// the cube's 48, a signed permutation of the axes) that maps each layout's texels onto its
// own texels, chart by chart, as an integer affine map of texel indices. Lat-long <-> cube
// has 16 (the quarter turns about the pole, the mirrors through a face centre's meridian
// and the equator), a camera layout <-> cube 8 (those fixing its view axis). The exact
// footprint integral is equivariant under them: output texel g(r) integrates the mirror
// image of r's footprint, so its weights are r's with each source texel mapped by g and
// each gradient moment by g's linear part. The gather computes one footprint per orbit.
struct TexelMap {
    int a[2][2] = {{1, 0}, {0, 1}};  // on texel offsets (x, y)
    int t[2] = {0, 0};               // on texel indices: i' = a i + t
    int chart = 0;                   // the image chart
    int wrap = 0;                    // the image's width where x is periodic (lat-long)
    void apply(int i, int j, int* oi, int* oj) const {
        int x = a[0][0] * i + a[0][1] * j + t[0];
        if (wrap) x = x < 0 ? x + wrap : x >= wrap ? x - wrap : x;
        *oi = x, *oj = a[1][0] * i + a[1][1] * j + t[1];
    }
};

struct GridSymmetry {
    static constexpr int kCharts = 6;
    TexelMap out[kCharts], src[kCharts];
};

// Layout L's texel map under M in chart c (false when M is not a symmetry of its grid
// there). Found from a texel and its two neighbours, then checked on 7x7 texels across the
// chart and at its corners (positions exact to 1e-6 px, the same image chart, inside the
// image).
bool chartSymmetry(const Layout& L, const Mat3& M, int c, int charts, TexelMap* m) {
    const int w = L.width(), h = L.height();
    const bool periodic = L.spec().kind == LayoutKind::LatLong && !L.spec().edgeSampled();
    double x0 = 0, y0 = 0, x1 = w, y1 = h;
    if (charts > 1 && !L.chartRect(c, &x0, &y0, &x1, &y1)) return false;
    auto usable = [&](Vec2 p) { return L.inside(p) && L.chart(p) == c; };
    auto image = [&](Vec2 p, Vec2* q) {
        Vec3 d;
        if (!L.direction(p, &d)) return false;
        *q = L.position(M * d);
        return true;
    };
    auto unwrap = [&](double x, double ref) {
        if (!periodic) return x;
        return x - ref > 0.5 * w ? x - w : x - ref < -0.5 * w ? x + w : x;
    };
    // A texel near the chart's centre with neighbours in the chart along both axes.
    const Vec2 p0{std::floor(0.5 * (x0 + x1)) + 0.5, std::floor(0.5 * (y0 + y1)) + 0.5};
    const int sx = usable({p0.x + 1, p0.y}) ? 1 : -1, sy = usable({p0.x, p0.y + 1}) ? 1 : -1;
    const Vec2 p1{p0.x + sx, p0.y}, p2{p0.x, p0.y + sy};
    Vec2 q0, q1, q2;
    if (!usable(p0) || !usable(p1) || !usable(p2) || !image(p0, &q0) || !image(p1, &q1) ||
        !image(p2, &q2))
        return false;
    const double col[2][2] = {{(unwrap(q1.x, q0.x) - q0.x) * sx, (q1.y - q0.y) * sx},
                              {(unwrap(q2.x, q0.x) - q0.x) * sy, (q2.y - q0.y) * sy}};
    int nonzero = 0;
    for (int r = 0; r < 2; ++r)
        for (int k = 0; k < 2; ++k) {
            const double v = col[k][r];
            const double rv = std::round(v);
            if (std::abs(v - rv) > 1e-6 || std::abs(rv) > 1) return false;
            m->a[r][k] = static_cast<int>(rv);
            nonzero += rv != 0;
        }
    if (nonzero != 2 || m->a[0][0] * m->a[1][1] - m->a[0][1] * m->a[1][0] == 0) return false;
    // q = A p + s for texel centres, so i' = A i + (A (1/2, 1/2) + s - (1/2, 1/2)).
    for (int r = 0; r < 2; ++r) {
        const double s = (r == 0 ? q0.x : q0.y) - m->a[r][0] * p0.x - m->a[r][1] * p0.y;
        const double tr = s + 0.5 * (m->a[r][0] + m->a[r][1]) - 0.5;
        if (std::abs(tr - std::round(tr)) > 1e-6) return false;
        m->t[r] = static_cast<int>(std::round(tr));
    }
    m->wrap = periodic ? w : 0;
    m->chart = charts > 1 ? L.chart(q0) : 0;
    auto check = [&](int i, int j) {
        const Vec2 p{i + 0.5, j + 0.5};
        if (!usable(p)) return true;  // (outside the valid region or the chart: skipped)
        Vec2 q;
        if (!image(p, &q)) return false;
        int oi, oj;
        m->apply(i, j, &oi, &oj);
        if (oi < 0 || oi >= w || oj < 0 || oj >= h) return false;
        if (charts > 1 && L.chart({oi + 0.5, oj + 0.5}) != m->chart) return false;
        const double dx = unwrap(q.x, oi + 0.5) - (oi + 0.5), dy = q.y - (oj + 0.5);
        if (std::abs(dx) <= 1e-6 && std::abs(dy) <= 1e-6) return true;
        // An edge-sampled cube's border texels lie on its face edges, each direction there
        // in two or three faces: position() names one of them, which may not be the face
        // M maps this one to. The texel there must then have the same direction.
        Vec3 d, e;
        return L.spec().edgeSampled() && L.direction(p, &d) &&
               L.direction({oi + 0.5, oj + 0.5}, &e) && length(e - M * d) <= 1e-9;
    };
    const int i0 = static_cast<int>(x0), i1 = static_cast<int>(std::ceil(x1)) - 1;
    const int j0 = static_cast<int>(y0), j1 = static_cast<int>(std::ceil(y1)) - 1;
    for (int b = 0; b < 7; ++b)
        for (int a = 0; a < 7; ++a)
            if (!check(i0 + (i1 - i0) * a / 6, j0 + (j1 - j0) * b / 6)) return false;
    return true;
}

// The symmetries both grids share, the identity first. Only lat-long, cube (with its
// chart rectangles), angular, mirror-ball and octahedral grids are tried; others get the
// identity alone.
std::vector<GridSymmetry> gridSymmetries(const Layout& from, const Layout& to) {
    std::vector<GridSymmetry> out(1);
    auto charts = [](const Layout& L) {
        const LayoutKind k = L.spec().kind;
        return k == LayoutKind::Cube ? 6 : k == LayoutKind::Paraboloid ? 0 : 1;
    };
    const int fc = charts(from), tc = charts(to);
    if (fc == 0 || tc == 0) return out;
    for (int c = 0; c < GridSymmetry::kCharts; ++c) {
        out[0].out[c].chart = out[0].src[c].chart = c;
        out[0].out[c].wrap = to.spec().kind == LayoutKind::LatLong ? to.width() : 0;
        out[0].src[c].wrap = from.spec().kind == LayoutKind::LatLong ? from.width() : 0;
    }
    const int perms[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
    for (const auto& perm : perms)
        for (int signs = 0; signs < 8; ++signs) {
            Mat3 M;
            for (int r = 0; r < 3; ++r)
                for (int k = 0; k < 3; ++k)
                    M.m[r][k] = k == perm[r] ? ((signs >> r) & 1 ? -1.0 : 1.0) : 0.0;
            if (M.isIdentity()) continue;
            GridSymmetry g;
            bool ok = true;
            for (int c = 0; c < tc && ok; ++c) ok = chartSymmetry(to, M, c, tc, &g.out[c]);
            for (int c = 0; c < fc && ok; ++c) ok = chartSymmetry(from, M, c, fc, &g.src[c]);
            if (ok) out.push_back(g);
        }
    return out;
}

class ExactArea {
  public:
    // A share of one source texel: output texel index and weight (a fraction of Omega_s).
    struct Piece {
        size_t cell;
        double weight;
    };

    ExactArea(const Image& src, const Layout& from, const Layout& to, int threads,
              const std::vector<double>& maxAbs)
        : src_(src),
          from_(from),
          to_(to),
          grid_(to, false),
          nc_(src.channels),
          ow_(to.width()),
          oh_(to.height()) {
        // The output's solid angle per pixel^2 at each texel centre and its slope across
        // the texel (differences a quarter texel either side), the pieces' density; NaN
        // marks texels partly outside the valid region, evaluated exactly per piece.
        const size_t n = static_cast<size_t>(ow_) * oh_;
        rho_.assign(n, 0.0f), gx_.assign(n, 0.0f), gy_.assign(n, 0.0f);
        chartOf_.resize(n);
        std::vector<double> rowMax(oh_, 0.0);
        parallelFor(oh_, threads, [&](int j) {
            std::vector<double> om(ow_);
            to_.rowSolidAngles(j, om.data());
            rowMax[j] = *std::max_element(om.begin(), om.end());
            for (int i = 0; i < ow_; ++i) {
                const size_t k = static_cast<size_t>(j) * ow_ + i;
                chartOf_[k] = -1;
                if (!(om[i] > 0)) continue;
                chartOf_[k] = static_cast<signed char>(to_.chart({i + 0.5, j + 0.5}));
                if (to_.texelPartial(i, j)) {
                    rho_[k] = std::numeric_limits<float>::quiet_NaN();
                    continue;
                }
                const Vec2 c{i + 0.5, j + 0.5};
                rho_[k] = static_cast<float>(to_.areaElement(c));
                gx_[k] = static_cast<float>(
                    2 * (to_.areaElement({c.x + 0.25, c.y}) - to_.areaElement({c.x - 0.25, c.y})));
                gy_[k] = static_cast<float>(
                    2 * (to_.areaElement({c.x, c.y + 0.25}) - to_.areaElement({c.x, c.y - 0.25})));
            }
        });
        const double maxOmega = *std::max_element(rowMax.begin(), rowMax.end());
        // 2^60 for the largest possible sum: 8x headroom below int64's range for the shares
        // the last sub-texel level moves between neighbours.
        scale_.resize(nc_);
        for (int c = 0; c < nc_; ++c)
            scale_[c] =
                maxAbs[c] > 0 && maxOmega > 0 ? std::ldexp(1.0, 60) / (maxAbs[c] * maxOmega) : 0.0;
        const LayoutKind fk = from_.spec().kind;
        multiChart_ = fk == LayoutKind::Cube || fk == LayoutKind::Paraboloid;
        maybePartial_ = from_.spec().edgeSampled() || fk == LayoutKind::Angular ||
                        fk == LayoutKind::MirrorBall || fk == LayoutKind::Paraboloid;
        setUpSeparableSource();
    }

    size_t cells() const { return static_cast<size_t>(ow_) * oh_; }

    // Source rows [j0, j1): add(cell, value x solid angle) for each share of each texel.
    // With symmetries (setSymmetries), only the first texel of each orbit is mapped and
    // split; its shares go, through each symmetry, from its image texel to the image cells.
    template <typename Add>
    void rows(int j0, int j1, const Add& add) const {
        const int w = from_.width();
        const size_t ng = syms_.size();
        std::vector<double> om(w), share(nc_), run(ng * nc_), scale(ng);
        std::vector<long long> runCell(ng);
        std::vector<const float*> vals(ng);
        std::vector<int> charts(w, 0), prevCharts;
        std::vector<char> mine(w, 1), prevMine;
        std::vector<Vertex> top(w + 1), bottom(w + 1);
        std::vector<Piece> pieces;
        bool haveBottom = false;
        // The cell's images under the symmetries, kept for the last cell asked (runs of
        // texels ask for the same one).
        std::vector<size_t> images(ng);
        long long imagesOf = -1;
        auto imagesOfCell = [&](size_t cell) -> const std::vector<size_t>& {
            if (static_cast<long long>(cell) == imagesOf) return images;
            const int ci = static_cast<int>(cell % ow_), cj = static_cast<int>(cell / ow_);
            images[0] = cell;
            for (size_t g = 1; g < ng; ++g) {
                int oi, oj;
                syms_[g].out[chartOf_[cell]].apply(ci, cj, &oi, &oj);
                images[g] = static_cast<size_t>(oj) * ow_ + oi;
            }
            imagesOf = static_cast<long long>(cell);
            return images;
        };
        // A share `factor` (a fraction of the texel's solid angle) of the current texel,
        // and of each of its images, to the cell and its images.
        auto put = [&](size_t cell, double factor) {
            const std::vector<size_t>& img = imagesOfCell(cell);
            for (size_t g = 0; g < ng; ++g) {
                for (int k = 0; k < nc_; ++k) share[k] = double(vals[g][k]) * factor * scale[g];
                add(img[g], share.data());
            }
        };
        for (int j = j0; j < j1; ++j) {
            if (!rowColumns(j, &mine)) {
                haveBottom = false;
                continue;
            }
            from_.rowSolidAngles(j, om.data());
            if (multiChart_)
                for (int i = 0; i < w; ++i) charts[i] = from_.chart({i + 0.5, j + 0.5});
            if (haveBottom && (!multiChart_ || charts == prevCharts) && mine == prevMine)
                std::swap(top, bottom);
            else
                vertexLine(j, charts, mine, top.data());
            vertexLine(j + 1, charts, mine, bottom.data());
            haveBottom = true, prevMine = mine;
            if (multiChart_) prevCharts = charts;
            // Consecutive texels wholly inside one output texel are summed first (in
            // double, in texel order; per symmetry, their images) and added once.
            std::fill(runCell.begin(), runCell.end(), -1);
            auto flush = [&] {
                for (size_t g = 0; g < ng; ++g)
                    if (runCell[g] >= 0) add(static_cast<size_t>(runCell[g]), &run[g * nc_]);
                std::fill(runCell.begin(), runCell.end(), -1);
            };
            for (int i = 0; i < w; ++i) {
                if (!(om[i] > 0) || !mine[i]) continue;
                const bool partial = maybePartial_ && from_.texelPartial(i, j);
                for (size_t g = 0; g < ng; ++g) {
                    int si = i, sj = j;
                    if (g > 0) syms_[g].src[0].apply(i, j, &si, &sj);
                    vals[g] = src_.at(si, sj);
                    // (a rim texel's image has its own solid angle, equal up to rounding)
                    scale[g] = partial && g > 0 ? from_.texelSolidAngle(si, sj) / om[i] : 1.0;
                }
                const bool chartEdge = i + 1 < w && charts[i + 1] != charts[i];
                const long long cell = top[i].cell;
                if (!partial && !chartEdge && cell >= 0 && cell == top[i + 1].cell &&
                    cell == bottom[i + 1].cell && cell == bottom[i].cell) {
                    const std::vector<size_t>& img = imagesOfCell(static_cast<size_t>(cell));
                    for (size_t g = 0; g < ng; ++g) {
                        const long long c = static_cast<long long>(img[g]);
                        double* r = &run[g * nc_];
                        if (c != runCell[g]) {
                            if (runCell[g] >= 0) add(static_cast<size_t>(runCell[g]), r);
                            runCell[g] = c;
                            std::fill(r, r + nc_, 0.0);
                        }
                        for (int k = 0; k < nc_; ++k) r[k] += double(vals[g][k]) * om[i];
                    }
                    continue;
                }
                Vertex centre;
                if (separable_)
                    centre = vertexAt(rowMid_[j].x * eastMid_[i] + rowMid_[j].y * north_);
                if (!partial && !chartEdge &&
                    splitByOneLine(top[i], top[i + 1], bottom[i + 1], bottom[i],
                                   separable_ ? &centre : nullptr, om[i], put))
                    continue;
                // Corners in order (i, j), (i+1, j), (i+1, j+1), (i, j+1); a right-hand
                // corner on a chart boundary is recomputed with this texel's chart.
                Vertex c[4] = {top[i], top[i + 1], bottom[i + 1], bottom[i]};
                if (chartEdge) {
                    c[1] = vertex({double(i + 1), double(j)}, charts[i]);
                    c[2] = vertex({double(i + 1), double(j + 1)}, charts[i]);
                }
                pieces.clear();
                const Vec2 s0{double(i), double(j)};
                if (partial) {
                    splitPartial(s0, charts[i], pieces);
                } else if (separable_) {
                    distribute(s0, 1.0, charts[i], c, 1.0, 0, pieces, &centre);
                } else {
                    distribute(s0, 1.0, charts[i], c, 1.0, 0, pieces);
                }
                flush();
                for (const Piece& p : pieces) put(p.cell, om[i] * p.weight);
            }
            flush();
        }
    }

    // The shared symmetries the scatter uses: those of a one-chart source that map its rows
    // onto rows (a subgroup: lat-long <-> cube keeps all 16, a light probe its mirrors),
    // where the output's texel maps are known for every chart. Identity first.
    void setSymmetries(std::vector<GridSymmetry> all) {
        syms_.clear();
        if (multiChart_ || all.size() > 32) all.resize(1);
        for (const GridSymmetry& g : all)
            if (g.src[0].a[0][1] == 0 && g.src[0].a[1][0] == 0) syms_.push_back(g);
        // Per row: the symmetries that keep it (those that move it elsewhere decide the
        // row: a lower image row means the row is not first of its orbits).
        const int h = from_.height(), w = from_.width();
        rowFirst_.assign(h, 1);
        rowKey_.assign(h, 0);
        for (int j = 0; j < h; ++j)
            for (size_t g = 1; g < syms_.size(); ++g) {
                const TexelMap& m = syms_[g].src[0];
                const int oj = m.a[1][1] * j + m.t[1];
                if (oj < j) rowFirst_[j] = 0;
                if (oj == j) rowKey_[j] |= 1u << g;
            }
        // The first-of-orbit columns for each set of row-keeping symmetries.
        columnMasks_.clear();
        for (int j = 0; j < h; ++j) {
            if (!rowFirst_[j] || columnMasks_.count(rowKey_[j])) continue;
            std::vector<char> m(w, 1);
            for (int i = 0; i < w; ++i)
                for (size_t g = 1; g < syms_.size(); ++g)
                    if (rowKey_[j] >> g & 1) {
                        int oi, oj;
                        syms_[g].src[0].apply(i, j, &oi, &oj);
                        if (oi < i) m[i] = 0;
                    }
            columnMasks_[rowKey_[j]] = std::move(m);
        }
    }

    // The common case of the slow path, done directly: a straight quadrilateral (under
    // 1/16 pixel, or its centre within kMaxBow of its corners' mean; see distribute) whose
    // corners lie in two neighbouring texels of one chart, both wholly valid, split by the
    // one grid line between them. False for anything else.
    template <typename Put>
    bool splitByOneLine(const Vertex& a, const Vertex& b, const Vertex& c, const Vertex& d,
                        const Vertex* centre, double omega, const Put& put) const {
        const Vertex* q[4] = {&a, &b, &c, &d};
        long long lo = a.cell, hi = a.cell;
        for (const Vertex* x : q) {
            if (x->cell < 0) return false;
            lo = std::min(lo, x->cell), hi = std::max(hi, x->cell);
        }
        for (const Vertex* x : q)
            if (x->cell != lo && x->cell != hi) return false;
        const int li = static_cast<int>(lo % ow_), lj = static_cast<int>(lo / ow_);
        const int hiI = static_cast<int>(hi % ow_), hj = static_cast<int>(hi / ow_);
        const int axis = hj == lj && hiI == li + 1 ? 0 : hiI == li && hj == lj + 1 ? 1 : -1;
        if (axis < 0 || chartOf_[lo] != chartOf_[hi] || chartOf_[lo] < 0) return false;
        if (std::isnan(rho_[lo]) || std::isnan(rho_[hi])) return false;
        const Vertex* x0 = q[0];
        double xmin = x0->p.x, xmax = xmin, ymin = x0->p.y, ymax = ymin;
        Polygon poly;
        poly.n = 4;
        for (int k = 0; k < 4; ++k) {
            poly.v[k] = {q[k]->p.x, q[k]->p.y};
            xmin = std::min(xmin, q[k]->p.x), xmax = std::max(xmax, q[k]->p.x);
            ymin = std::min(ymin, q[k]->p.y), ymax = std::max(ymax, q[k]->p.y);
        }
        if (xmax - xmin > 0.0625 || ymax - ymin > 0.0625) {
            if (!centre || xmax - xmin > kMaxQuadExtent || ymax - ymin > kMaxQuadExtent)
                return false;
            const double mx = 0.25 * (a.p.x + b.p.x + c.p.x + d.p.x);
            const double my = 0.25 * (a.p.y + b.p.y + c.p.y + d.p.y);
            if (std::hypot(mx - centre->p.x, my - centre->p.y) > kMaxBow) return false;
        }
        Polygon below;
        clipAxis(poly, axis, axis == 0 ? double(hiI) : double(hj), true, &below);
        Vec2 mAll, mLo{};
        const double all = polygonArea(poly, &mAll);
        const double aLo = below.n >= 3 ? polygonArea(below, &mLo) : 0.0, aHi = all - aLo;
        if (!(all > 0)) return false;
        const Vec2 mHi =
            aHi > 0 ? Vec2{(all * mAll.x - aLo * mLo.x) / aHi, (all * mAll.y - aLo * mLo.y) / aHi}
                    : mAll;
        const double wLo = aLo * density(li, lj, 0, mLo), wHi = aHi * density(hiI, hj, 0, mHi);
        if (!(wLo >= 0 && wHi >= 0 && wLo + wHi > 0)) return false;
        put(static_cast<size_t>(lo), omega * wLo / (wLo + wHi));
        put(static_cast<size_t>(hi), omega * wHi / (wLo + wHi));
        return true;
    }

    // Fixed-point sums of value x solid angle: every addition exact, so the result does
    // not depend on their order.
    void addFixed(std::int64_t* acc, size_t cell, const double* f) const {
        std::int64_t* a = acc + cell * nc_;
        for (int c = 0; c < nc_; ++c) {
            const double x = f[c] * scale_[c];  // rounded half away from zero
            a[c] += static_cast<std::int64_t>(x >= 0 ? x + 0.5 : x - 0.5);
        }
    }

    // The output image from the summed fixed-point accumulators.
    void finish(const std::int64_t* acc, Image& out, int threads) const {
        parallelFor(oh_, threads, [&](int j) {
            std::vector<double> om(ow_);
            to_.rowSolidAngles(j, om.data());
            float* o = out.at(0, j);
            const std::int64_t* a = acc + static_cast<size_t>(j) * ow_ * nc_;
            for (int i = 0; i < ow_; ++i, o += nc_, a += nc_)
                for (int c = 0; c < nc_; ++c)
                    o[c] = om[i] > 0 && scale_[c] > 0
                               ? static_cast<float>(double(a[c]) / (scale_[c] * om[i]))
                               : 0.0f;
        });
    }

  private:
    Vertex vertexAt(Vec3 d) const { return grid_.vertexAt(d); }
    Vertex vertex(Vec2 s, int chart) const { return vertexAt(from_.extendedDirection(s, chart)); }

    // The grid points of source line y, each with the chart of the texel to its right (the
    // last with its left neighbour's).
    // Only the corners of texels with mine[] set.
    void vertexLine(int y, const std::vector<int>& charts, const std::vector<char>& mine,
                    Vertex* out) const {
        const int w = from_.width();
        auto needed = [&](int x) { return (x < w && mine[x]) || (x > 0 && mine[x - 1]); };
        if (separable_) {
            // D = cos(lat) E(x) + sin(lat) N (see setUpSeparableSource).
            const Vec3 d0 = from_.extendedDirection({0.0, double(y)}, 0);
            const double sl = dot(north_, d0), cl = dot(east_[0], d0);
            for (int x = 0; x <= w; ++x)
                if (needed(x)) out[x] = vertexAt(cl * east_[x] + sl * north_);
            return;
        }
        for (int x = 0; x <= w; ++x)
            if (needed(x)) out[x] = vertex({double(x), double(y)}, charts[std::min(x, w - 1)]);
    }

    // Row j's first-of-orbit columns into *mine; false when the row has none.
    bool rowColumns(int j, std::vector<char>* mine) const {
        if (syms_.size() <= 1) return true;  // (mine stays all set)
        if (!rowFirst_[j]) return false;
        *mine = columnMasks_.at(rowKey_[j]);
        return true;
    }

    // A lat-long source's grid directions are D = cos(lat) E(lon) + sin(lat) N in every
    // preset (the formula times a fixed frame, layout.h): E(x) on the equator, N the pole.
    // Computed from the layout itself and checked on a few points; other sources evaluate
    // every grid point.
    void setUpSeparableSource() {
        separable_ = false;
        if (from_.spec().kind != LayoutKind::LatLong) return;
        const int w = from_.width(), h = from_.height();
        east_.resize(w + 1);
        for (int x = 0; x <= w; ++x) east_[x] = from_.extendedDirection({double(x), 0.5 * h}, 0);
        Vec3 n = normalize(cross(east_[0], east_[w / 4]));
        if (dot(n, from_.extendedDirection({0.5 * w, 0.25 * h}, 0)) < 0) n = -1.0 * n;
        north_ = n;
        for (int k = 0; k < 7; ++k) {
            const double x = std::fmod(k * 0.37 + 0.05, 1.0) * w;
            const double y = std::floor(std::fmod(k * 0.29 + 0.02, 1.0) * h);
            const int xi = static_cast<int>(x);
            const Vec3 d0 = from_.extendedDirection({0.0, y}, 0);
            const Vec3 s = dot(east_[0], d0) * east_[xi] + dot(north_, d0) * north_;
            if (length(s - from_.extendedDirection({double(xi), y}, 0)) > 1e-12) return;
        }
        separable_ = true;
        // The same at texel centres, for the slow path's straightness check.
        eastMid_.resize(w), rowMid_.resize(h);
        for (int x = 0; x < w; ++x) eastMid_[x] = from_.extendedDirection({x + 0.5, 0.5 * h}, 0);
        for (int y = 0; y < h; ++y) {
            const Vec3 d0 = from_.extendedDirection({0.5, y + 0.5}, 0);
            rowMid_[y] = {dot(eastMid_[0], d0), dot(north_, d0)};
        }
    }

    // The source texel square at s0 (side `size`, source chart sc) whose corners are c[],
    // carrying `share` of its texel: pieces appended with weights summing to `share`.
    void distribute(Vec2 s0, double size, int sc, const Vertex* c, double share, int depth,
                    std::vector<Piece>& pieces, const Vertex* centre = nullptr) const {
        const size_t first = pieces.size();
        const Vec2 mid{s0.x + 0.5 * size, s0.y + 0.5 * size};
        // The square's centre must map to its quadrilateral's bilinear centre (the mean of
        // its corners) within kMaxBow: else its edges are curved enough for their chords to
        // misplace its shares, and it is split.
        // (A quadrilateral under 1/16 output pixel bows by less than kMaxBow wherever the
        // output map's curvature is under 2 per pixel, i.e. except within a pixel of a
        // singular point, where texels are not that small: no centre needed.)
        // The quadrilateral clipped as it is, its pieces scaled to `share`; false (nothing
        // appended) when it cannot be clipped or no piece has weight.
        auto clipped = [&] {
            if (!clip(c, pieces)) return false;
            double sum = 0;
            for (size_t k = first; k < pieces.size(); ++k) sum += pieces[k].weight;
            if (!(sum > 0)) {
                pieces.resize(first);
                return false;
            }
            for (size_t k = first; k < pieces.size(); ++k) pieces[k].weight *= share / sum;
            return true;
        };
        if (depth == 0 && TexelGrid::tiny(c) && clipped()) return;
        const Vertex m = centre ? *centre : vertex(mid, sc);
        if ((depth >= kMaxDepth || grid_.straight(c, m)) && clipped()) return;
        if (depth >= kMaxDepth) {
            if (m.cell >= 0) pieces.push_back({static_cast<size_t>(m.cell), share});
            return;
        }
        // 2x2 sub-squares: the 5 new grid points, and shares from the source's own density.
        const double h = 0.5 * size;
        const Vertex e[5] = {vertex({mid.x, s0.y}, sc), vertex({s0.x + size, mid.y}, sc),
                             vertex({mid.x, s0.y + size}, sc), vertex({s0.x, mid.y}, sc), m};
        const Vertex sub[4][4] = {{c[0], e[0], e[4], e[3]},
                                  {e[0], c[1], e[1], e[4]},
                                  {e[4], e[1], c[2], e[2]},
                                  {e[3], e[4], e[2], c[3]}};
        const Vec2 origin[4] = {s0, {mid.x, s0.y}, mid, {s0.x, mid.y}};
        double wts[4], sum = 0;
        for (int k = 0; k < 4; ++k)
            sum += wts[k] = from_.areaElement({origin[k].x + 0.5 * h, origin[k].y + 0.5 * h});
        for (int k = 0; k < 4; ++k)
            distribute(origin[k], h, sc, sub[k], sum > 0 ? share * wts[k] / sum : 0.25 * share,
                       depth + 1, pieces);
    }

    // A texel partly outside the source's valid region: 8x8 sub-texels, those whose centre
    // is valid sharing the texel by their area elements.
    void splitPartial(Vec2 s0, int sc, std::vector<Piece>& pieces) const {
        constexpr int kSub = 8;
        const double h = 1.0 / kSub;
        double wts[kSub][kSub], sum = 0;
        for (int b = 0; b < kSub; ++b)
            for (int a = 0; a < kSub; ++a) {
                const Vec2 m{s0.x + (a + 0.5) * h, s0.y + (b + 0.5) * h};
                wts[b][a] = from_.inside(m) ? from_.areaElement(m) : 0.0;
                sum += wts[b][a];
            }
        if (!(sum > 0)) {  // a sliver: whole to the output texel of its valid point
            const Vertex m = vertex(from_.nearestValid({s0.x + 0.5, s0.y + 0.5}), sc);
            if (m.cell >= 0) pieces.push_back({static_cast<size_t>(m.cell), 1.0});
            return;
        }
        Vertex grid[kSub + 1][kSub + 1];
        for (int b = 0; b <= kSub; ++b)
            for (int a = 0; a <= kSub; ++a) grid[b][a] = vertex({s0.x + a * h, s0.y + b * h}, sc);
        for (int b = 0; b < kSub; ++b)
            for (int a = 0; a < kSub; ++a) {
                if (!(wts[b][a] > 0)) continue;
                const Vertex c[4] = {grid[b][a], grid[b][a + 1], grid[b + 1][a + 1],
                                     grid[b + 1][a]};
                distribute({s0.x + a * h, s0.y + b * h}, h, sc, c, wts[b][a] / sum, 3, pieces);
            }
    }

    // The quadrilateral c[] of output positions clipped against the output grid: pieces
    // with unnormalized weights (area x area element) appended; false as TexelGrid::clip.
    bool clip(const Vertex* c, std::vector<Piece>& pieces) const {
        return grid_.clip(c, 4, [&](int i, int j, int ch, const Moments& m) {
            const double rho = density(i, j, ch, {i + 0.5 + m.x / m.a, j + 0.5 + m.y / m.a});
            if (rho > 0) pieces.push_back({static_cast<size_t>(j) * ow_ + i, m.a * rho});
        });
    }

    // The output's solid angle per pixel^2 at m in texel (i, j) of chart ch: linear over
    // the texel, or evaluated (0 outside the valid region) where the texel is partial.
    double density(int i, int j, int ch, Vec2 m) const {
        const size_t k = static_cast<size_t>(j) * ow_ + i;
        if (std::isnan(rho_[k])) {
            Vec3 d;
            return to_.tap(m, ch, &d);
        }
        return rho_[k] + gx_[k] * (m.x - i - 0.5) + gy_[k] * (m.y - j - 0.5);
    }

    const Image& src_;
    const Layout& from_;
    const Layout& to_;
    const TexelGrid grid_;
    const int nc_, ow_, oh_;
    std::vector<double> scale_;
    std::vector<float> rho_, gx_, gy_;
    std::vector<signed char> chartOf_;  // chart of each output texel, -1 outside
    std::vector<GridSymmetry> syms_ = std::vector<GridSymmetry>(1);  // the identity first
    std::vector<char> rowFirst_;    // rows holding first-of-orbit texels
    std::vector<unsigned> rowKey_;  // per row: the symmetries that keep it, as bits
    std::map<unsigned, std::vector<char>> columnMasks_;  // first-of-orbit columns per key
    bool separable_ = false;
    bool multiChart_ = false, maybePartial_ = false;  // of the source
    std::vector<Vec3> east_, eastMid_;
    std::vector<Vec2> rowMid_;  // (cos lat, sin lat) of each row's centre line
    Vec3 north_;
};

// The exact area filter where the source is not much finer than the output (1:1, 2x and
// magnification), by gathering: each output texel's footprint is mapped into the source
// and clipped against the source's texel grid, L_o = sum_s W_os / Omega_o, with Omega_o the
// texel's exact solid angle. A piece's weight integrates the source texel's density model
// over it (piece, rowSolidAngle, pieceSolidAngle), whose mean is the texel's exact solid
// angle.
//
// The footprint is the polygon of the texel's edges mapped into the source, each edge a
// polyline through its mapped corners and midpoint, bisected further where a segment's
// mapped midpoint lies more than kGatherSagitta from its chord (up to 8 segments, each with
// its midpoint), and each (start, midpoint, end) read as a parabola (bulge). An edge's
// polyline depends on the edge alone, so neighbouring texels share it and their
// footprints tile the source exactly: the pieces of one source texel sum to its whole
// area, and with a density whose mean over the texel is Omega_s the flux is conserved to
// rounding. A footprint around a lat-long pole is the cap between its outline and the
// pole's line. Where an edge cannot be resolved (it crosses an octahedral fold, a disc rim
// or the valid region's edge) the texel is split into 2x2 sub-texels, whose outer edges are
// the halves of its own (the neighbours' polylines still), recursively to kGatherMaxDepth;
// a sub-texel still unresolved there is point-sampled at its centre with its own solid
// angle (times its valid fraction at a rim). Those sub-texels, near singular points and in
// partial output texels, are the only place where the flux is not exact.
//
// Reconstruction: piecewise linear in source pixels, mean-preserving (Jones 1999, second
// order): L(x) = L_s + g_s . (x - c_s) over texel s, g_s the central differences of its
// neighbours, limited (Barth & Jespersen 1989) so that L stays within the range of the
// texel and its four neighbours: no new extremum, no negative value from positive data.
// A piece's gradient term is weighted by the texel's mean density, so it sums to zero over
// the texel and the flux stays exact. Whole source texels inside a footprint contribute
// L_s Omega_s exactly (the term vanishes), so when minifying this is the integral of the
// piecewise-constant source except along the footprint's boundary; when magnifying it is
// the linear reconstruction, smooth where the source is.
//
// Orbits. Where both grids share symmetries (gridSymmetries: lat-long <-> cube 16, a camera
// layout <-> cube 8), only the first texel of each orbit (lowest index) is clipped; its
// footprint becomes a list of taps (source texel, weight on its value, moments on its
// gradient), which every symmetry maps to its image texel, the moments turned by the
// symmetry's linear part. The images of one block's texels are gathered one symmetry at a
// time, so the source texels read together lie together. The output is then exactly
// equivariant; the direct path differs from it (3e-4 of the mean at worst) only where
// sub-texels are point-sampled, which are not exactly mirror-symmetric there.
//
// Each output texel is computed by one thread in a fixed order: results do not depend on
// the thread count.

// Largest distance (source pixels) between a footprint segment's mapped midpoint and its
// chord before the segment is bisected. The midpoint is a vertex and the segment read as
// the parabola through the three points, so what is misplaced is of higher order (the
// lat-long -> cube constant comes back to 5e-6; 1.3e-4 with chords alone).
constexpr double kGatherSagitta = 4e-3;
// Bisections of one footprint edge (8 segments, 17 points with their midpoints).
constexpr int kEdgeDepth = 3;
// Most sub-texel levels below an output texel (64x64 sub-texels, only along the curves
// where the map is singular or the valid region ends).
constexpr int kGatherMaxDepth = 6;
// Largest footprint (source pixels) clipped whole (a pole's cap excepted): larger ones are
// split.
constexpr double kGatherExtent = 24.0;

// The Barth-Jespersen factor that keeps a texel's linear reconstruction (value c, slopes
// whose largest excursion over the texel is ext) within [lo, hi]; 0 where ext is (lim is 0
// there, so no division by zero and no branch).
inline float limiterFactor(float c, float lo, float hi, float ext) {
    const float lim = std::min(ext, std::min(hi - c, c - lo));
    return lim / std::max(ext, std::numeric_limits<float>::min());
}

// The second-order fit of an area element about a point, rho(dx, dy) its value at the
// offset (dx, dy): f = {rho, d/dx, d/dy, d2/dx2, d2/dxdy, d2/dy2} from central differences
// h either side (nine points). False when rho is not positive at one of them (outside the
// valid region).
template <typename Rho>
bool secondOrderFit(const Rho& rho, double h, double* f) {
    const double r0 = rho(0, 0), xm = rho(-h, 0), xp = rho(h, 0), ym = rho(0, -h), yp = rho(0, h);
    const double pp = rho(h, h), pm = rho(h, -h), mp = rho(-h, h), mm = rho(-h, -h);
    f[0] = r0;
    f[1] = (xp - xm) / (2 * h), f[2] = (yp - ym) / (2 * h);
    f[3] = (xp - 2 * r0 + xm) / (h * h);
    f[4] = (pp - pm - mp + mm) / (4 * h * h);
    f[5] = (yp - 2 * r0 + ym) / (h * h);
    return r0 > 0 && xm > 0 && xp > 0 && ym > 0 && yp > 0 && pp > 0 && pm > 0 && mp > 0 && mm > 0;
}

// The values and limited gradients (AreaGather::spanGradient) of a span of N texels of NC
// channels whose four neighbours all exist, into g (per texel: values, x slopes, y slopes):
// v the span's first value, row the stride between rows. The slopes are computed for the
// vectorizer (fixed trip count, no aliasing, no branch), then interleaved.
template <int NC, int N>
void interiorSpanGradient(const float* __restrict v, long long row, float* __restrict g) {
    float gx[N * NC], gy[N * NC];
    for (int k = 0; k < N * NC; ++k) {
        const float c = v[k], m0 = v[k - NC], p0 = v[k + NC], m1 = v[k - row], p1 = v[k + row];
        const float sx = 0.5f * (p0 - m0), sy = 0.5f * (p1 - m1);
        const float lo = std::min(std::min(std::min(c, m0), std::min(p0, m1)), p1);
        const float hi = std::max(std::max(std::max(c, m0), std::max(p0, m1)), p1);
        const float phi = limiterFactor(c, lo, hi, 0.5f * (std::abs(sx) + std::abs(sy)));
        gx[k] = phi * sx, gy[k] = phi * sy;
    }
    for (int t = 0; t < N; ++t)
        for (int k = 0; k < NC; ++k) {
            float* o = g + 3 * NC * t;
            o[k] = v[NC * t + k], o[NC + k] = gx[NC * t + k], o[2 * NC + k] = gy[NC * t + k];
        }
}

class AreaGather {
  public:
    static constexpr int kSpan = 16;  // source texels whose gradients are computed together

    // A footprint edge: the output segment a -> b (chart c) and its image, points from
    // start to end, each with its parameter along the edge (0..1) and whether the segment
    // to the next point is resolved (straight to within kGatherSagitta, both ends valid).
    // Every resolved segment carries its mapped midpoint, so the points come in triples
    // (start, midpoint, end) through which each piece of the edge is a parabola.
    struct EdgeLine {
        static constexpr int kMax = (2 << kEdgeDepth) + 1;
        Vec2 a, b;
        int c = 0;
        int n = 0;
        Vertex v[kMax];
        double t[kMax];
        bool ok[kMax];
        bool resolved() const {
            for (int k = 0; k + 1 < n; ++k)
                if (!ok[k]) return false;
            return true;
        }
        void add(const Vertex& x, double tx, bool okx) { v[n] = x, t[n] = tx, ok[n] = okx, ++n; }
    };

    // One row's horizontal edges, packed (most have 3 points).
    struct EdgeRow {
        std::vector<int> start;
        std::vector<Vertex> v;
        std::vector<double> t;
        std::vector<char> ok;
        std::vector<Vec2> ends;
        std::vector<int> chart;
        void clear() {
            start.assign(1, 0), v.clear(), t.clear(), ok.clear(), ends.clear(), chart.clear();
        }
        void push(const EdgeLine& e) {
            v.insert(v.end(), e.v, e.v + e.n), t.insert(t.end(), e.t, e.t + e.n);
            ok.insert(ok.end(), e.ok, e.ok + e.n);
            ends.push_back(e.a), ends.push_back(e.b), chart.push_back(e.c);
            start.push_back(static_cast<int>(v.size()));
        }
        void get(int x, EdgeLine* e) const {
            const int s0 = start[x];
            e->n = start[x + 1] - s0;
            for (int k = 0; k < e->n; ++k)
                e->v[k] = v[s0 + k], e->t[k] = t[s0 + k], e->ok[k] = ok[s0 + k];
            e->a = ends[2 * x], e->b = ends[2 * x + 1], e->c = chart[x];
        }
    };

    // A footprint's weight on source texel (i, j) (chart ch): a times its value plus
    // (bx, by) times its gradient (only when `linear`).
    struct Tap {
        int i, j, ch;
        bool linear;
        double a, bx, by;
    };
    // A row's texel computed here (one per orbit): its taps [begin, end).
    struct Texel {
        int i, j, chart;
        size_t begin, end;
        // Its solid angle, or the sum of its taps' weights (byWeights).
        double omega;
        bool partial;
    };

    // One thread's working memory, reused across its rows: source texels' densities (by
    // texel) and gradients (by span of kSpan texels) for what recent rows touched, both
    // direct-mapped by index; the row buffers; the block's taps.
    struct Cache {
        static constexpr size_t kSlots = 1 << 16, kSpanSlots = kSlots / kSpan;
        explicit Cache(int nc)
            : stride(3 * size_t(kSpan) * nc), key(kSpanSlots, -1), values(kSpanSlots * stride) {}
        size_t stride;
        std::vector<long long> key;
        // Per span of kSpan texels, per texel: its values, x slopes and y slopes (together, so
        // that a tap reads one cache line).
        std::vector<float> values;
        // Per texel: its density model (pieceSolidAngle); allocated at the first use (3.6 MB
        // per thread that lat-long sources, with their rows' tables, never touch).
        std::vector<long long> densityKey;
        std::vector<double> densities;
        std::vector<Vertex> top, bottom;
        EdgeRow topEdges, bottomEdges;
        std::vector<Tap> taps;
        std::vector<Texel> texels;
        size_t first = 0;  // the current texel's first tap
        // The current texel's taps do not measure its solid angle to 1e-6: it has
        // point-sampled sub-texels, or pieces of a mirror ball's rim texels (whose area
        // element diverges at the rim, so no model of it holds there).
        bool approximate = false;
    };

    // byWeights: texels at a rim or whose taps are approximate (Cache::approximate) are
    // divided by their taps' weights, so that constants stay constant there (the area filter); else
    // by their exact solid angles, so that the flux they carry is kept (the exact filter).
    AreaGather(const Image& src, const Layout& from, const Layout& to,
               std::vector<GridSymmetry> symmetries, bool byWeights)
        : src_(src),
          from_(from),
          to_(to),
          grid_(from, true),
          nc_(src.channels),
          ow_(to.width()),
          syms_(std::move(symmetries)),
          byWeights_(byWeights),
          spans_((from.width() + kSpan - 1) / kSpan) {
        const LayoutKind fk = from.spec().kind, tk = to.spec().kind;
        maybePartial_ = from.spec().edgeSampled() || fk == LayoutKind::Angular ||
                        fk == LayoutKind::MirrorBall || fk == LayoutKind::Paraboloid;
        outMultiChart_ = tk == LayoutKind::Cube || tk == LayoutKind::Paraboloid;
        outMaybePartial_ = to.spec().edgeSampled() || tk == LayoutKind::Angular ||
                           tk == LayoutKind::MirrorBall || tk == LayoutKind::Paraboloid;
        for (int c = 0; grid_.multiChart() && c < GridSymmetry::kCharts; ++c) {
            std::array<double, 4> r;
            if (!from.chartRect(c, &r[0], &r[1], &r[2], &r[3])) break;
            rects_.push_back(r);
        }
        if (maybePartial_ && !grid_.multiChart()) {
            // Discs and edge-sampled borders: each row's run of whole texels around the
            // centre column, [rowLo_, rowHi_) (the valid region is convex), by bisection.
            const int w = from.width(), h = from.height(), c = w / 2;
            auto whole = [&](int i, int j) {
                return from.inside({i + 0.5, j + 0.5}) && !from.texelPartial(i, j);
            };
            rowLo_.assign(h, c), rowHi_.assign(h, c);
            for (int j = 0; j < h; ++j) {
                if (!whole(c, j)) continue;
                int lo = 0, hi = c;  // whole(hi); the first whole texel is in [lo, hi]
                while (lo < hi) {
                    const int m = (lo + hi) / 2;
                    if (whole(m, j))
                        hi = m;
                    else
                        lo = m + 1;
                }
                rowLo_[j] = lo;
                lo = c, hi = w - 1;  // whole(lo); the last whole texel is in [lo, hi]
                while (lo < hi) {
                    const int m = (lo + hi + 1) / 2;
                    if (whole(m, j))
                        lo = m;
                    else
                        hi = m - 1;
                }
                rowHi_[j] = lo + 1;
            }
        }
        if (fk == LayoutKind::LatLong) {
            // The lat-long's area element depends on the row alone: each row's exact texel
            // solid angle and the element's slope across the row.
            const int w = from.width(), h = from.height();
            // The element is A cos(lat) with lat linear in y, rho(y + t) = A cos(c + b t): b
            // and rho' follow exactly from rho at y and a quarter texel either side
            // (rho(y + h) + rho(y - h) = 2 rho(y) cos(b h), rho(y + h) - rho(y - h) =
            // 2 rho'(y) sin(b h) / b), then rho'' = -b^2 rho and so on: its Taylor series to
            // the fourth order about each row's centre line, whose remainder is below 1e-9
            // of the row's solid angle for h >= 16.
            rowRho_.resize(h), rowSlope_.resize(h), rowDensity_.resize(5 * size_t(h));
            std::vector<double> om(w);
            constexpr double q = 0.25;
            for (int j = 0; j < h; ++j) {
                from.rowSolidAngles(j, om.data());
                const double x = 0.5 * w, y = j + 0.5, r0 = from.areaElement({x, y});
                const double rm = from.areaElement({x, y - q}), rp = from.areaElement({x, y + q});
                const double bq = r0 > 0 ? std::acos(std::min(1.0, 0.5 * (rp + rm) / r0)) : 0.0;
                const double d1 = (rp - rm) / (2 * q) * (bq > 1e-12 ? bq / std::sin(bq) : 1.0);
                const double b2 = bq * bq / (q * q);
                double* rd = &rowDensity_[5 * size_t(j)];
                rd[0] = om[w / 2], rd[1] = d1, rd[2] = -b2 * r0, rd[3] = -b2 * d1,
                rd[4] = b2 * b2 * r0;
                rowRho_[j] = om[w / 2], rowSlope_[j] = d1;
            }
        }
    }

    // Output rows [j0, j1) into `out` (rows of nc values per texel), and every texel of
    // their orbits whose first member (lowest index) lies in them.
    void rows(int j0, int j1, Image& out, Cache& cache) const {
        std::vector<double> om(ow_), omNext(ow_), sum(nc_);
        std::vector<int> charts(ow_, 0), chartsNext(ow_, 0), prevCharts;
        std::vector<char> mine(ow_), mineNext(ow_), need(ow_);
        // Per row: its top and bottom grid points (each with the chart of the texel to its
        // right, the last with its left neighbour's) and edges, where a texel of the row
        // computed here needs them; its vertical edges are made texel by texel, the right
        // one becoming the next texel's left.
        std::vector<Vertex>&top = cache.top, &bottom = cache.bottom;
        top.resize(ow_ + 1), bottom.resize(ow_ + 1);
        EdgeRow &topEdges = cache.topEdges, &bottomEdges = cache.bottomEdges;
        auto rowInfo = [&](int j, std::vector<double>& o, std::vector<int>& c,
                           std::vector<char>& m) {
            to_.rowSolidAngles(j, o.data());
            for (int i = 0; i < ow_; ++i) {
                if (outMultiChart_) c[i] = to_.chart({i + 0.5, j + 0.5});
                m[i] = o[i] > 0 && firstOfOrbit(i, j, c[i], partialOut(i, j));
            }
        };
        rowInfo(j0, om, charts, mine);
        bool haveBottom = false;
        for (int j = j0; j < j1; ++j) {
            if (j + 1 < j1) rowInfo(j + 1, omNext, chartsNext, mineNext);
            auto chartAt = [&](int x) { return charts[std::min(x, ow_ - 1)]; };
            // The grid points of texels x with m[x] set (and their right neighbours'), and
            // those texels' edges.
            auto line = [&](int y, const std::vector<char>& m, std::vector<Vertex>& pts,
                            EdgeRow& edges) {
                for (int x = 0; x <= ow_; ++x)
                    if ((x < ow_ && m[x]) || (x > 0 && m[x - 1]))
                        pts[x] = checkedVertex({double(x), double(y)}, chartAt(x));
                edges.clear();
                EdgeLine e;
                for (int x = 0; x < ow_; ++x) {
                    if (!m[x]) {
                        e.n = 0, e.a = e.b = {0, 0}, e.c = 0;
                        edges.push(e);
                        continue;
                    }
                    const Vec2 a{double(x), double(y)}, b{x + 1.0, double(y)};
                    // A right end on a chart boundary, with this texel's formula.
                    const Vertex vb =
                        chartAt(x + 1) == charts[x] ? pts[x + 1] : checkedVertex(b, charts[x]);
                    edgeLine(a, b, charts[x], pts[x], vb, &e);
                    edges.push(e);
                }
            };
            if (haveBottom && charts == prevCharts) {
                std::swap(top, bottom), std::swap(topEdges, bottomEdges);
            } else {
                line(j, mine, top, topEdges);
            }
            // The bottom line serves the next row too (as its top, when its charts agree).
            for (int x = 0; x < ow_; ++x) need[x] = mine[x] || (j + 1 < j1 && mineNext[x]);
            line(j + 1, need, bottom, bottomEdges);
            haveBottom = true, prevCharts = charts;
            // Top, right, bottom, left; the right and left edges by pointer, so that a right
            // edge becomes the next texel's left without copying (an EdgeLine is 1 KB).
            EdgeLine edges[4];
            EdgeLine *right = &edges[1], *left = &edges[3];
            bool leftDone = false;  // *right holds texel i - 1's right edge
            for (int i = 0; i < ow_; ++i) {
                if (!(om[i] > 0)) {
                    float* o = out.at(i, j);
                    for (int k = 0; k < nc_; ++k) o[k] = 0.0f;
                }
                if (!mine[i]) {
                    leftDone = false;
                    continue;
                }
                const int ch = charts[i];
                if (leftDone && charts[i - 1] == ch)
                    std::swap(left, right);
                else  // (top[i] and bottom[i] carry this texel's chart)
                    edgeLine({double(i), double(j)}, {double(i), j + 1.0}, ch, top[i], bottom[i],
                             left);
                const Vec2 a{i + 1.0, double(j)}, b{i + 1.0, j + 1.0};
                if (i + 1 < ow_ && charts[i + 1] == ch)
                    edgeLine(a, b, ch, top[i + 1], bottom[i + 1], right);
                else
                    edgeLine(a, b, ch, checkedVertex(a, ch), checkedVertex(b, ch), right);
                leftDone = true;
                cache.first = cache.taps.size(), cache.approximate = false;
                const bool partial = partialOut(i, j);
                double r[4];
                if (partial && clippedTexel(i, j, ch, r)) {
                    // An edge-sampled border texel: its half or quarter inside the chart's
                    // rectangle, edges of its own (its neighbours' edges are the whole
                    // texels' lines, which it shares only in part).
                    EdgeLine clipped[4];
                    const Vertex v00 = checkedVertex({r[0], r[1]}, ch),
                                 v10 = checkedVertex({r[2], r[1]}, ch),
                                 v01 = checkedVertex({r[0], r[3]}, ch),
                                 v11 = checkedVertex({r[2], r[3]}, ch);
                    edgeLine({r[0], r[1]}, {r[2], r[1]}, ch, v00, v10, &clipped[0]);
                    edgeLine({r[2], r[1]}, {r[2], r[3]}, ch, v10, v11, &clipped[1]);
                    edgeLine({r[0], r[3]}, {r[2], r[3]}, ch, v01, v11, &clipped[2]);
                    edgeLine({r[0], r[1]}, {r[0], r[3]}, ch, v00, v01, &clipped[3]);
                    const EdgeLine* e[4] = {&clipped[0], &clipped[1], &clipped[2], &clipped[3]};
                    square({double(i), double(j)}, 1.0, ch, e, 0, cache);
                } else {
                    topEdges.get(i, &edges[0]), bottomEdges.get(i, &edges[2]);
                    const EdgeLine* e[4] = {&edges[0], right, &edges[2], left};
                    square({double(i), double(j)}, 1.0, ch, e, 0, cache);
                }
                double omega = om[i];
                if (byWeights_ && (partial || cache.approximate)) {
                    omega = 0;
                    for (size_t k = cache.first; k < cache.taps.size(); ++k)
                        omega += cache.taps[k].a;
                }
                cache.texels.push_back({i, j, ch, cache.first, cache.taps.size(), omega, partial});
            }
            // Each symmetry's images of the texels computed so far, one symmetry at a time
            // (the source texels one of them reads lie together, so their gradients are
            // computed about once), at the block's end or when the taps fill 650 KB (a
            // larger batch is no faster, and each thread's vector, doubling, held 8 MB).
            if (j + 1 == j1 || cache.taps.size() > (1u << 14)) {
                for (const GridSymmetry& g : syms_)
                    for (const Texel& t : cache.texels) {
                        int oi, oj;
                        g.out[t.chart].apply(t.i, t.j, &oi, &oj);
                        // (An image of a rim texel whose solid angle rounds to 0 belongs to
                        // its own row's zeroing, not to this orbit.)
                        if (t.partial && !(to_.texelSolidAngle(oi, oj) > 0)) continue;
                        const double omega =
                            t.partial && !byWeights_ ? to_.texelSolidAngle(oi, oj) : t.omega;
                        const Tap *b = cache.taps.data() + t.begin, *e = cache.taps.data() + t.end;
                        const bool single = !grid_.multiChart();
                        if (nc_ == 3 && single)
                            gatherTexel<3, true>(b, e, g, sum.data(), cache);
                        else if (nc_ == 3)
                            gatherTexel<3, false>(b, e, g, sum.data(), cache);
                        else if (single)
                            gatherTexel<0, true>(b, e, g, sum.data(), cache);
                        else
                            gatherTexel<0, false>(b, e, g, sum.data(), cache);
                        float* o = out.at(oi, oj);
                        const double inv = omega > 0 ? 1 / omega : 0.0;
                        for (int k = 0; k < nc_; ++k) o[k] = static_cast<float>(sum[k] * inv);
                    }
                cache.taps.clear(), cache.texels.clear();
            }
            std::swap(om, omNext), std::swap(charts, chartsNext), std::swap(mine, mineNext);
        }
    }

  private:
    static Vertex invalid() {
        Vertex v;
        v.d = {0, 0, 0};
        v.p = {std::numeric_limits<double>::quiet_NaN(), 0.0};
        return v;
    }
    static bool valid(const Vertex& v) { return !std::isnan(v.p.x); }

    // The output point q, with chart c's formula, as a vertex of the source grid (invalid
    // outside the output's valid region).
    Vertex checkedVertex(Vec2 q, int c) const {
        if (outMaybePartial_ && !to_.inside(q)) return invalid();
        return grid_.vertexAt(to_.extendedDirection(q, c));
    }

    // The polyline of the output edge a -> b (chart c) whose ends map to va, vb.
    void edgeLine(Vec2 a, Vec2 b, int c, const Vertex& va, const Vertex& vb, EdgeLine* e) const {
        e->a = a, e->b = b, e->c = c, e->n = 0;
        e->add(va, 0.0, true);
        bisect(a, b, 0.0, 1.0, c, va, vb, 0, e);
        e->add(vb, 1.0, true);
    }
    // Appends the points strictly between a and b (the midpoint of a straight segment, or
    // those of its halves), or marks the segment unresolved.
    void bisect(Vec2 a, Vec2 b, double ta, double tb, int c, const Vertex& va, const Vertex& vb,
                int depth, EdgeLine* e) const {
        if (!valid(va) || !valid(vb)) {
            e->ok[e->n - 1] = false;
            return;
        }
        const Vec2 m{0.5 * (a.x + b.x), 0.5 * (a.y + b.y)};
        const double tm = 0.5 * (ta + tb);
        const Vertex vm = checkedVertex(m, c);
        if (valid(vm) && straight(va, vm, vb)) {
            e->add(vm, tm, true);
            return;
        }
        if (depth >= kEdgeDepth || !valid(vm)) {
            e->ok[e->n - 1] = false;
            return;
        }
        bisect(a, m, ta, tm, c, va, vm, depth + 1, e);
        e->add(vm, tm, true);
        bisect(m, b, tm, tb, c, vm, vb, depth + 1, e);
    }

    // True when m lies within kGatherSagitta of the chord a-b in the source (in m's chart,
    // continued; unwrapped across the lat-long seam).
    bool straight(const Vertex& a, const Vertex& m, const Vertex& b) const {
        Vec2 pa = a.p, pb = b.p;
        if (grid_.multiChart()) {
            const int ch = from_.chart(m.p);
            if (from_.chart(pa) != ch && !from_.extendedPosition(a.d, ch, &pa)) return false;
            if (from_.chart(pb) != ch && !from_.extendedPosition(b.d, ch, &pb)) return false;
        }
        if (grid_.periodicX()) pa.x = grid_.unwrap(pa.x, m.p.x), pb.x = grid_.unwrap(pb.x, m.p.x);
        if (grid_.crossesFold(pa, m.p, pb)) return false;
        const double dx = 0.5 * (pa.x + pb.x) - m.p.x, dy = 0.5 * (pa.y + pb.y) - m.p.y;
        return dx * dx + dy * dy <= kGatherSagitta * kGatherSagitta;
    }

    // The two halves of edge e at its parameter 1/2. Its point there, and the halves'
    // midpoints where they have none (a half of a straight edge), are mapped; a split edge
    // belongs to a texel that is subdivided, so its neighbour is unresolved too (the same
    // edge) or shares only the unchanged points.
    void split(const EdgeLine& e, EdgeLine* first, EdgeLine* second) const {
        const Vec2 m{0.5 * (e.a.x + e.b.x), 0.5 * (e.a.y + e.b.y)};
        int k = 0;
        while (k + 1 < e.n && e.t[k + 1] <= 0.5) ++k;  // e.t[k] <= 1/2 < e.t[k + 1]
        const bool have = e.t[k] == 0.5;
        const Vertex vm = have ? e.v[k] : checkedVertex(m, e.c);
        const bool okMid = have ? e.ok[k] : e.ok[k];
        first->a = e.a, first->b = m, second->a = m, second->b = e.b;
        first->c = second->c = e.c;
        first->n = second->n = 0;
        for (int i = 0; i <= k; ++i)
            if (e.t[i] < 0.5) first->add(e.v[i], 2 * e.t[i], e.ok[i]);
        first->add(vm, 1.0, true);
        second->add(vm, 0.0, okMid);
        for (int i = k + 1; i < e.n; ++i) second->add(e.v[i], 2 * e.t[i] - 1, e.ok[i]);
        for (EdgeLine* h : {first, second})
            if (h->n == 2 && h->ok[0]) {  // a half of a straight segment: its own midpoint
                const Vertex x = h->v[1];
                const Vec2 hm{0.5 * (h->a.x + h->b.x), 0.5 * (h->a.y + h->b.y)};
                const Vertex vq = checkedVertex(hm, h->c);
                h->n = 1;
                h->add(vq, 0.5, true);
                h->add(x, 1.0, true);
                if (!valid(vq)) h->ok[0] = h->ok[1] = false;
            }
    }

    // The output square at o (side `size`, chart oc) with edges e[] (top and bottom left to
    // right, right and left top to bottom): its taps added to the current texel's.
    void square(Vec2 o, double size, int oc, const EdgeLine* const* e, int depth,
                Cache& cache) const {
        bool resolved = true;
        for (int k = 0; k < 4; ++k) resolved = resolved && e[k]->resolved();
        if (resolved) {
            // Around the square: top, right, bottom reversed, left reversed (each edge's
            // last point is the next edge's first).
            Vertex poly[4 * (EdgeLine::kMax - 1)];
            int n = 0;
            for (int k = 0; k + 1 < e[0]->n; ++k) poly[n++] = e[0]->v[k];
            for (int k = 0; k + 1 < e[1]->n; ++k) poly[n++] = e[1]->v[k];
            for (int k = e[2]->n - 1; k > 0; --k) poly[n++] = e[2]->v[k];
            for (int k = e[3]->n - 1; k > 0; --k) poly[n++] = e[3]->v[k];
            double orientation = 1;
            if (grid_.clip(
                    poly, n,
                    [&](int i, int j, int ch, const Moments& m) { piece(i, j, ch, m, cache); },
                    kGatherExtent, true, &orientation)) {
                for (int k = 0; k < 4; ++k) bulge(*e[k], k < 2 ? orientation : -orientation, cache);
                return;
            }
        }
        if (depth >= kGatherMaxDepth) {
            point({o.x + 0.5 * size, o.y + 0.5 * size}, size, oc, cache);
            return;
        }
        // 2x2 sub-squares: the outer edges' halves, and the cross through the centre.
        const double h = 0.5 * size;
        EdgeLine halves[4][2], cross[4];
        for (int k = 0; k < 4; ++k) split(*e[k], &halves[k][0], &halves[k][1]);
        const Vec2 c{o.x + h, o.y + h};
        const Vertex vc = checkedVertex(c, oc);
        edgeLine({c.x, o.y}, c, oc, halves[0][1].v[0], vc, &cross[0]);         // up
        edgeLine(c, {o.x + size, c.y}, oc, vc, halves[1][1].v[0], &cross[1]);  // right
        edgeLine(c, {c.x, o.y + size}, oc, vc, halves[2][1].v[0], &cross[2]);  // down
        edgeLine({o.x, c.y}, c, oc, halves[3][1].v[0], vc, &cross[3]);         // left
        const EdgeLine* sub[4][4] = {
            {&halves[0][0], &cross[0], &cross[3], &halves[3][0]},  // top left
            {&halves[0][1], &halves[1][0], &cross[1], &cross[0]},  // top right
            {&cross[3], &cross[2], &halves[2][0], &halves[3][1]},  // bottom left
            {&cross[1], &halves[1][1], &halves[2][1], &cross[2]},  // bottom right
        };
        const Vec2 origin[4] = {o, {c.x, o.y}, {o.x, c.y}, c};
        for (int k = 0; k < 4; ++k) square(origin[k], h, oc, sub[k], depth + 1, cache);
    }

    // The edges are parabolas through each triple (start, midpoint, end) of their points,
    // not the polygon's chords: the segment between the two adds (1/3) of the triangle's
    // signed area, cross(m - a, b - a) / 6, to the footprint (to the source texel holding
    // the midpoint). The neighbour across the edge takes the same area away, so the tiling
    // stays exact. `sign`: the polygon's orientation, negated for an edge traversed backwards.
    void bulge(const EdgeLine& e, double sign, Cache& cache) const {
        for (int k = 0; k + 2 < e.n; k += 2) {
            const Vertex &va = e.v[k], &vm = e.v[k + 1], &vb = e.v[k + 2];
            Vec2 a = va.p, b = vb.p;
            const Vec2 m = vm.p;
            int ch = 0;
            if (grid_.multiChart()) {
                ch = from_.chart(m);
                if (from_.chart(a) != ch && !from_.extendedPosition(va.d, ch, &a)) continue;
                if (from_.chart(b) != ch && !from_.extendedPosition(vb.d, ch, &b)) continue;
            }
            if (grid_.periodicX()) a.x = grid_.unwrap(a.x, m.x), b.x = grid_.unwrap(b.x, m.x);
            const double area =
                sign * ((m.x - a.x) * (b.y - a.y) - (m.y - a.y) * (b.x - a.x)) / 6.0;
            const int i = std::clamp(static_cast<int>(std::floor(m.x)), 0, from_.width() - 1);
            const int j = std::clamp(static_cast<int>(std::floor(m.y)), 0, from_.height() - 1);
            // (A sliver along the edge: the texel's value and the area element at m are
            // accurate enough, and the same from both sides.)
            double w;
            if (maybePartial_ && from_.texelPartial(i, j)) {
                // (m on the valid region's edge, a disc's rim, may round to just outside it:
                // 2e-4 of a texel at the paraboloid's rim was lost, constants 2.5e-6 off.)
                Vec3 d;
                const double rho = from_.tap(m, ch, &d);
                w = area * (rho > 0 ? rho : from_.tap(from_.nearestValid(m), ch, &d));
            } else {
                w = area * (rowRho_.empty() ? from_.areaElement(m)
                                            : rowRho_[j] + rowSlope_[j] * (m.y - j - 0.5));
            }
            add(cache, i, j, ch, false, w, 0.0, 0.0);
        }
    }

    // A sub-square's sample: the reconstruction at its centre times its solid angle. One
    // on the edge of the output's valid region is weighted by its valid fraction (4x4
    // points) and sampled at their mean.
    void point(Vec2 q, double size, int oc, Cache& cache) const {
        cache.approximate = true;
        double fraction = 1;
        if (outMaybePartial_ && !(to_.inside({q.x - 0.5 * size, q.y - 0.5 * size}) &&
                                  to_.inside({q.x + 0.5 * size, q.y - 0.5 * size}) &&
                                  to_.inside({q.x - 0.5 * size, q.y + 0.5 * size}) &&
                                  to_.inside({q.x + 0.5 * size, q.y + 0.5 * size}))) {
            int n = 0;
            double sx = 0, sy = 0;
            for (int b = 0; b < 4; ++b)
                for (int a = 0; a < 4; ++a) {
                    const Vec2 r{q.x + (a - 1.5) * 0.25 * size, q.y + (b - 1.5) * 0.25 * size};
                    if (to_.inside(r)) ++n, sx += r.x, sy += r.y;
                }
            if (n == 0) return;
            fraction = n / 16.0, q = {sx / n, sy / n};
        }
        const double w = to_.areaElement(q) * size * size * fraction;
        if (!(w > 0)) return;
        const Vec2 p = from_.lookupPosition(to_.extendedDirection(q, oc));
        const int i = std::clamp(static_cast<int>(std::floor(p.x)), 0, from_.width() - 1);
        const int j = std::clamp(static_cast<int>(std::floor(p.y)), 0, from_.height() - 1);
        const bool linear = !(maybePartial_ && from_.texelPartial(i, j));
        add(cache, i, j, from_.chart(p), linear, w, linear ? w * (p.x - i - 0.5) : 0.0,
            linear ? w * (p.y - j - 0.5) : 0.0);
    }

    // Piece of source texel (i, j), chart ch, with moments m about the texel's centre (px).
    // Its solid angle: exact on a flat grid (Moments::w), else the integral of the texel's
    // density model (rowSolidAngle for lat-long rows, pieceSolidAngle). Its gradient moments
    // use the texel's mean density, so that they sum to zero over the texel.
    void piece(int i, int j, int ch, const Moments& m, Cache& cache) const {
        if (maybePartial_ && from_.texelPartial(i, j)) {
            // (Partial texels have no gradient. Their pieces' solid angles: exact on a flat
            // grid, else partialPieceSolidAngle.)
            if (from_.singularRim()) cache.approximate = true;
            add(cache, i, j, ch, false,
                grid_.exactPieces() ? m.w : partialPieceSolidAngle(i, j, ch, m), 0.0, 0.0);
            return;
        }
        const double* md = rowRho_.empty() ? density(i, j, cache) : &rowDensity_[5 * size_t(j)];
        if (m.a > 1 - 1e-9) {  // the whole texel: its solid angle, no slope or gradient term
            add(cache, i, j, ch, false, md[0], 0.0, 0.0);
            return;
        }
        const double w = grid_.exactPieces() ? m.w
                         : rowRho_.empty()   ? pieceSolidAngle(md, m)
                                             : rowSolidAngle(md, m);
        add(cache, i, j, ch, true, w, md[0] * m.x, md[0] * m.y);
    }

    // The solid angle of a piece of a partial texel (a disc's rim, an edge-sampled border),
    // whose density model pieceSolidAngle cannot take (its mean is over the valid part of
    // the texel only, and a disc's density may not continue smoothly past the rim): the
    // area element's quadratic Taylor model about the piece's centroid, its Hessian from
    // second differences 1/16 px either side, integrated with the piece's central second
    // moments: a rho(c) + tr(H C) / 2, exact to third order in the piece's size. (With the
    // centroid rule alone, the second-order term dropped, a light probe magnified 2x into a
    // light probe came back 1.12e-6 off a constant; under 5.1e-7 with it.) The centroid
    // rule where a difference point leaves the valid region (slivers) or where the density
    // diverges at the rim (the mirror ball).
    double partialPieceSolidAngle(int i, int j, int ch, const Moments& m) const {
        const Vec2 c{i + 0.5 + m.x / m.a, j + 0.5 + m.y / m.a};
        Vec3 d;
        auto rho = [&](double dx, double dy) { return from_.tap({c.x + dx, c.y + dy}, ch, &d); };
        if (from_.singularRim()) return m.a * rho(0, 0);
        double f[6];
        if (!secondOrderFit(rho, 1.0 / 16, f)) return m.a * f[0];
        const double cxx = m.xx - m.x * m.x / m.a, cyy = m.yy - m.y * m.y / m.a,
                     cxy = m.xy - m.x * m.y / m.a;
        return m.a * f[0] + 0.5 * (f[3] * cxx + 2 * f[4] * cxy + f[5] * cyy);
    }

    // A lat-long piece's solid angle from its row's series rd = {mean, d1 .. d4} (the
    // derivatives of the element along y): sum d_n / n! int dy^n, the constant term set so
    // that the mean over the texel (int dy^2 = 1/12, int dy^4 = 1/80) is the row's exact one.
    static double rowSolidAngle(const double* rd, const Moments& m) {
        const double c = rd[0] - rd[2] / 24 - rd[4] / 1920;
        return c * m.a + rd[1] * m.y + rd[2] / 2 * m.yy + rd[3] / 6 * m.y3 + rd[4] / 24 * m.y4;
    }

    // The integral over a piece (moments m about the texel centre) of the density model
    // md: rho(d) = c + g . d + d^T H d / 2, its mean over the texel md[0] (the texel's
    // exact solid angle), so c = md[0] - (Hxx + Hyy) / 24; md = {mean, gx, gy, Hxx, Hxy, Hyy}.
    static double pieceSolidAngle(const double* md, const Moments& m) {
        const double c = md[0] - (md[3] + md[5]) / 24;
        return c * m.a + md[1] * m.x + md[2] * m.y +
               0.5 * (md[3] * m.xx + 2 * md[4] * m.xy + md[5] * m.yy);
    }

    // Adds a tap to the current texel's, merged with a recent one on the same source texel
    // (a footprint's pieces and slivers of one texel come close together).
    static void add(Cache& cache, int i, int j, int ch, bool linear, double a, double bx,
                    double by) {
        const size_t stop =
            std::max(cache.first, cache.taps.size() > 8 ? cache.taps.size() - 8 : 0);
        for (size_t k = cache.taps.size(); k-- > stop;) {
            Tap& t = cache.taps[k];
            if (t.i == i && t.j == j && t.ch == ch) {
                t.a += a, t.bx += bx, t.by += by, t.linear = t.linear || linear;
                return;
            }
        }
        cache.taps.push_back({i, j, ch, linear, a, bx, by});
    }

    // Texel taps [t, end) seen through symmetry g, into sum: each mapped texel's value
    // times a, plus its gradient times the moments turned by g's linear part. NC: the
    // channel count when it is known at compile time (the sums stay in registers), else 0;
    // Single: a one-chart source (one texel map, held in registers). Everything the loop
    // reads is hoisted into locals: the span cache's refills are calls, after which the
    // compiler would reload members.
    template <int NC, bool Single>
    __attribute__((noinline)) void gatherTexel(const Tap* t, const Tap* end, const GridSymmetry& g,
                                               double* sum, Cache& cache) const {
        const int nc = NC > 0 ? NC : nc_;
        double local[NC > 0 ? NC : 1] = {};
        double* acc = sum;
        if constexpr (NC > 0) acc = local;
        for (int k = 0; k < nc; ++k) acc[k] = 0.0;
        const float* pixels = src_.pixels.data();
        const size_t row = static_cast<size_t>(src_.width) * nc;
        const long long spans = spans_;
        long long* keys = cache.key.data();
        float* values = cache.values.data();
        const size_t stride = NC > 0 ? 3 * size_t(kSpan) * NC : cache.stride;
        const TexelMap m0 = g.src[0];
        for (; t != end; ++t) {
            const TexelMap& m = Single ? m0 : g.src[t->ch];
            int i, j;
            m.apply(t->i, t->j, &i, &j);
            if (!t->linear) {
                const float* v = pixels + j * row + static_cast<size_t>(i) * nc;
                for (int k = 0; k < nc; ++k) acc[k] += t->a * v[k];
                continue;
            }
            const double bx = m.a[0][0] * t->bx + m.a[0][1] * t->by;
            const double by = m.a[1][0] * t->bx + m.a[1][1] * t->by;
            // gradient(), inlined: the texel's value, x slope and y slope.
            const unsigned s = static_cast<unsigned>(i) / kSpan;
            const long long key = static_cast<long long>(j) * spans + s;
            const size_t slot = static_cast<size_t>(key) % Cache::kSpanSlots;
            float* span = values + slot * stride;
            if (__builtin_expect(keys[slot] != key, 0))
                keys[slot] = key, spanGradient(static_cast<int>(s) * kSpan, j, span);
            const float* v = span + (static_cast<unsigned>(i) % kSpan) * stride / kSpan;
            for (int k = 0; k < nc; ++k)
                acc[k] += t->a * v[k] + bx * v[nc + k] + by * v[2 * nc + k];
        }
        if constexpr (NC > 0)
            for (int k = 0; k < nc; ++k) sum[k] = local[k];
    }

    // True when output texel (i, j) (chart c) has the lowest index of its orbit under the
    // symmetries: the one whose footprint is computed. For a partial texel (at a rim), among
    // the images whose own solid angle is positive: one that rounds to 0 is zeroed by its
    // own row, so every output texel has exactly one writer.
    bool firstOfOrbit(int i, int j, int c, bool partial) const {
        const long long self = static_cast<long long>(j) * ow_ + i;
        for (size_t k = 1; k < syms_.size(); ++k) {
            int oi, oj;
            syms_[k].out[c].apply(i, j, &oi, &oj);
            if (static_cast<long long>(oj) * ow_ + oi < self &&
                (!partial || to_.texelSolidAngle(oi, oj) > 0))
                return false;
        }
        return true;
    }
    bool partialOut(int i, int j) const { return outMaybePartial_ && to_.texelPartial(i, j); }

    // For an edge-sampled output, texel (i, j) of chart c clipped to the chart's valid
    // rectangle, r = {x0, y0, x1, y1}: a cube face's (chartRect), or the lat-long's, whose
    // texel centres lie on the poles and the seam, [1/2, w - 1/2] x [1/2, h - 1/2]. False
    // for other outputs: a disc's rim is curved, and its texels are subdivided.
    bool clippedTexel(int i, int j, int c, double* r) const {
        if (!to_.spec().edgeSampled()) return false;
        double x0 = 0.5, y0 = 0.5, x1 = to_.width() - 0.5, y1 = to_.height() - 0.5;
        if (outMultiChart_ && !to_.chartRect(c, &x0, &y0, &x1, &y1)) return false;
        r[0] = std::max<double>(i, x0), r[1] = std::max<double>(j, y0);
        r[2] = std::min<double>(i + 1, x1), r[3] = std::min<double>(j + 1, y1);
        return r[0] < r[2] && r[1] < r[3];
    }

    // Source texel (i, j)'s density (solid angle per pixel^2), quadratic (pieceSolidAngle):
    // the mean, which is the texel's exact solid angle, and the slopes and curvatures of the
    // area element from central differences a quarter texel either side (not for lat-long
    // sources: their rows' tables).
    const double* density(int i, int j, Cache& cache) const {
        const long long idx = static_cast<long long>(j) * from_.width() + i;
        const size_t slot = static_cast<size_t>(idx) % Cache::kSlots;
        if (cache.densities.empty())
            cache.densityKey.assign(Cache::kSlots, -1), cache.densities.resize(Cache::kSlots * 6);
        double* md = cache.densities.data() + slot * 6;
        if (cache.densityKey[slot] == idx) return md;
        cache.densityKey[slot] = idx;
        densityModel(from_, {i + 0.5, j + 0.5}, from_.texelSolidAngle(i, j), md);
        return md;
    }

    // The quadratic density model of a source texel centred at c with solid angle omega
    // (pieceSolidAngle), from the area element at c and a quarter texel around it.
    static void densityModel(const Layout& L, Vec2 c, double omega, double* md) {
        auto rho = [&](double dx, double dy) { return L.areaElement({c.x + dx, c.y + dy}); };
        secondOrderFit(rho, 0.25, md);  // (the texel lies inside the valid region)
        md[0] = omega;
    }

    // The span cache (gatherTexel reads it): a source texel's record is its nc values, then
    // its nc limited slopes per source pixel along x, then along y. Computed and cached a
    // span of kSpan texels of a row at a time (the taps of neighbouring footprints read
    // neighbouring texels).
    // Texels i0 .. i0 + kSpan - 1 of row j into g, each as a record of the span cache.
    // Gradients are central differences limited (Barth & Jespersen) so that the linear
    // reconstruction stays within the range of the texel and its four neighbours; the
    // largest excursion over the texel is at a corner, |sx|/2 + |sy|/2.
    void spanGradient(int i0, int j, float* g) const {
        const int w = from_.width(), n = std::min(kSpan, w - i0);
        const float* v = src_.at(i0, j);
        if (n == kSpan && spanInterior(i0, j)) {  // all four neighbours, in one chart
            const long long row = static_cast<long long>(w) * nc_;
            switch (nc_) {
                case 1:
                    return interiorSpanGradient<1, kSpan>(v, row, g);
                case 3:
                    return interiorSpanGradient<3, kSpan>(v, row, g);
                case 4:
                    return interiorSpanGradient<4, kSpan>(v, row, g);
                default:
                    break;  // (the general loop below)
            }
        }
        for (int t = 0; t < n; ++t) {
            const int i = i0 + t;
            const int ch = grid_.multiChart() ? from_.chart({i + 0.5, j + 0.5}) : 0;
            const float* n4[4] = {neighbour(i - 1, j, ch), neighbour(i + 1, j, ch),
                                  neighbour(i, j - 1, ch), neighbour(i, j + 1, ch)};
            for (int k = 0; k < nc_; ++k) {
                const float c = v[t * nc_ + k];
                float lo = c, hi = c, sd[2];
                for (int axis = 0; axis < 2; ++axis) {
                    const float *m = n4[2 * axis], *p = n4[2 * axis + 1];
                    sd[axis] = m && p ? 0.5f * (p[k] - m[k]) : p ? p[k] - c : m ? c - m[k] : 0.0f;
                    if (m) lo = std::min(lo, m[k]), hi = std::max(hi, m[k]);
                    if (p) lo = std::min(lo, p[k]), hi = std::max(hi, p[k]);
                }
                const float phi =
                    limiterFactor(c, lo, hi, 0.5f * (std::abs(sd[0]) + std::abs(sd[1])));
                float* o = g + 3 * t * nc_;
                o[k] = c, o[nc_ + k] = phi * sd[0], o[2 * nc_ + k] = phi * sd[1];
            }
        }
    }

    // True when every texel of the span from (i0, j) has its four neighbours in its own
    // chart and none is partial.
    bool spanInterior(int i0, int j) const {
        if (j < 1 || j + 1 >= from_.height()) return false;
        if (maybePartial_) {
            if (grid_.multiChart() || rowLo_.empty()) return false;
            return i0 >= std::max(rowLo_[j - 1], rowLo_[j + 1]) &&
                   i0 + kSpan <= std::min(rowHi_[j - 1], rowHi_[j + 1]) && i0 - 1 >= rowLo_[j] &&
                   i0 + kSpan + 1 <= rowHi_[j];
        }
        if (!grid_.multiChart()) return i0 >= 1 && i0 + kSpan + 1 <= from_.width();
        for (const auto& r : rects_)
            if (i0 - 1 >= r[0] && i0 + kSpan + 1 <= r[2] && j - 1 >= r[1] && j + 2 <= r[3])
                return true;
        return false;
    }

    // Source texel (i, j) when it is a valid neighbour in chart ch (across the lat-long
    // seam, never across a chart edge or into a partial texel), else null.
    const float* neighbour(int i, int j, int ch) const {
        const int w = from_.width(), h = from_.height();
        if (j < 0 || j >= h) return nullptr;
        if (grid_.periodicX()) i = i < 0 ? i + w : i >= w ? i - w : i;
        if (i < 0 || i >= w) return nullptr;
        if (grid_.multiChart() && from_.chart({i + 0.5, j + 0.5}) != ch) return nullptr;
        if (maybePartial_ && from_.texelPartial(i, j)) return nullptr;
        return src_.at(i, j);
    }

    const Image& src_;
    const Layout& from_;
    const Layout& to_;
    const TexelGrid grid_;
    const int nc_, ow_;
    bool maybePartial_ = false, outMultiChart_ = false, outMaybePartial_ = false;
    std::vector<double> rowRho_, rowSlope_;
    std::vector<double> rowDensity_;  // lat-long sources: each row's density model
    std::vector<GridSymmetry> syms_;
    bool byWeights_ = false;
    std::vector<std::array<double, 4>> rects_;  // multi-chart sources' chart rectangles
    int spans_ = 0;                             // spans of kSpan texels per source row
    std::vector<int> rowLo_, rowHi_;            // partial sources' whole texels per row
};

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

// The exact area filters: every source value finite (else false, and the mip-map path
// takes over). Scattering (ExactArea) where its per-thread fixed-point sums and density
// model take no more memory than the pyramid the mip-map path would build (a third of the
// source), which holds where the source has about 9x the output's pixels (one thread; 15x
// for two); otherwise gathering (AreaGather), for every pair of layouts. The gather's
// pieces measure solid angle to about 1e-6 (constant maps come back constant), so that it
// serves the area filter too: exact pieces on a lat-long's rows (rowSolidAngle), the flat
// regions of a cube or an octahedral square (TexelGrid::flat) and the equal-area square's
// constant density; a quadratic density model elsewhere (the paraboloid, mirror balls,
// light probes of 256 px and more), quadrature for smaller light probes, whose area
// element the model does not follow at the rim; partial source texels (rims, OpenEXR's
// edge-sampled borders) by partialPieceSolidAngle. Footprints across folds are subdivided
// (TexelGrid::crossesFold), footprints around a cube's corner clipped in every face they
// reach (TexelGrid::clip), an edge-sampled output's border texels clipped to their half or
// quarter (clippedTexel), and texels at a disc's rim, with point-sampled sub-texels or
// reading a mirror ball's rim texels divided by their taps' weights (byWeights). (A quarter texel
// of OpenEXR's cube on a peak of the source, a lobe centred on a cube corner, is smaller than the
// source texel holding the peak and gets that texel's flat top: 5.1e-4 off, 6.5x the error of the
// texels inside, but under the 6.5e-4 of an exact integral of the piecewise-constant source and the
// mip-map path's 6.7e-4 there; Resample.NoSeams...)
bool exactArea(const Image& src, const Layout& from, const Layout& to, int threads,
               const ResampleOptions& opt, ResampleResult* res) {
    const size_t inValues = src.pixels.size();
    const size_t outValues = static_cast<size_t>(to.width()) * to.height() * src.channels;
    const size_t budget = inValues * sizeof(float) / 3;
    // Per output texel: the fixed-point sums (8 bytes per value per thread) and the
    // density model (3 floats, shared).
    const size_t outTexels = static_cast<size_t>(to.width()) * to.height();
    const size_t shared = (3 * sizeof(float) + 1) * outTexels;
    const int maxThreads =
        budget > shared
            ? static_cast<int>(std::min<size_t>(threads, (budget - shared) / (8 * outValues)))
            : 0;
    const int nc = src.channels;
    // One pass over the source: its flux (summed as computeFlux does: per row in double,
    // rows in order) and its largest |value| per channel (the fixed-point scale); any NaN
    // or infinity declines.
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
    if (!finite) return false;
    std::vector<double> maxAbs(nc, 0.0);
    for (size_t k = 0; k < rowMax.size(); ++k)
        maxAbs[k % nc] = std::max(maxAbs[k % nc], double(rowMax[k]));
    res->fluxIn.assign(nc, 0.0);
    for (int j = 0; j < src.height; ++j)
        for (int c = 0; c < nc; ++c) res->fluxIn[c] += rowSums[static_cast<size_t>(j) * nc + c];

    std::atomic<int> rowsDone{0};
    auto progress = [&](int rows, int of) {
        const int done = rowsDone += rows;
        if (opt.progress) opt.progress(static_cast<double>(done) / of);
    };
    res->image = Image::uninitialized(to.width(), to.height(), nc, src.channelNames);
    res->image.metadata = src.metadata;
    // Both paths compute one texel per orbit of the grids' shared symmetries.
    std::vector<GridSymmetry> syms = gridSymmetries(from, to);
    if (!opt.useSymmetry) syms.resize(1);
    if (maxThreads < 1) {
        // Too little memory for the scatter's sums (the source is not many times finer
        // than the output): gather, one output row at a time.
        const AreaGather ag(src, from, to, std::move(syms), opt.filter == Filter::Area);
        const int blockRows = 8, blocks = (to.height() + blockRows - 1) / blockRows;
        std::atomic<int> next{0};
        parallelFor(threads, threads, [&](int) {
            AreaGather::Cache cache(nc);
            for (int b; (b = next++) < blocks;) {
                const int j0 = b * blockRows, j1 = std::min(to.height(), j0 + blockRows);
                ag.rows(j0, j1, res->image, cache);
                progress(j1 - j0, to.height());
            }
        });
        return true;
    }
    ExactArea ea(src, from, to, threads, maxAbs);
    ea.setSymmetries(std::move(syms));
    const int chunkRows = 8, chunks = (src.height + chunkRows - 1) / chunkRows;
    std::vector<std::vector<std::int64_t>> acc(maxThreads);
    std::atomic<int> next{0};
    parallelFor(maxThreads, maxThreads, [&](int t) {
        acc[t].assign(ea.cells() * nc, 0);
        std::int64_t* a = acc[t].data();
        for (int k; (k = next++) < chunks;) {
            const int j0 = k * chunkRows, j1 = std::min(src.height, j0 + chunkRows);
            ea.rows(j0, j1, [&](size_t cell, const double* f) { ea.addFixed(a, cell, f); });
            progress(j1 - j0, src.height);
        }
    });
    for (int t = 1; t < maxThreads; ++t)
        for (size_t k = 0; k < acc[0].size(); ++k) acc[0][k] += acc[t][k];
    ea.finish(acc[0].data(), res->image, threads);
    return true;
}

}  // namespace

int detail::sharedGridSymmetries(const Layout& a, const Layout& b) {
    return static_cast<int>(gridSymmetries(a, b).size());
}

ResampleResult resample(const Image& src, const Layout& from, const Layout& to,
                        const ResampleOptions& opt) {
    if (src.width != from.width() || src.height != from.height())
        throw Error(ErrorKind::Usage,
                    "image is " + std::to_string(src.width) + "x" + std::to_string(src.height) +
                        " but its layout " + from.spec().describe() + " expects " +
                        std::to_string(from.width()) + "x" + std::to_string(from.height()));
    const int threads = resolveThreads(opt.threads);
    const int nc = src.channels;
    ResampleResult res;
    if ((opt.filter == Filter::Area || opt.filter == Filter::Exact) &&
        exactArea(src, from, to, threads, opt, &res)) {
        res.fluxOut = computeFlux(res.image, to, threads);
        res.relativeFluxDifference = relativeFluxDifference(res.fluxIn, res.fluxOut);
        return res;
    }
    // Everything else, and the area filter where the exact one declines: the mip-map path.
    ResampleOptions mip = opt;
    if (mip.filter == Filter::Fast || mip.filter == Filter::Exact) mip.filter = Filter::Area;
    const Resampler r(src, from, to, mip, threads);

    res.image = Image::uninitialized(to.width(), to.height(), nc, src.channelNames);
    res.image.metadata = src.metadata;
    Image& out = res.image;
    std::atomic<int> rowsDone{0};
    std::vector<double> rowFluxes(static_cast<size_t>(out.height) * nc, 0.0);
    const int blocks = (out.height + kCell - 1) / kCell;
    parallelFor(blocks, threads, [&](int b) {
        const int j0 = b * kCell, j1 = std::min(out.height, j0 + kCell);
        r.block(out, j0, j1, rowFluxes.data());
        const int done = rowsDone += j1 - j0;
        if (opt.progress) opt.progress(static_cast<double>(done) / out.height);
    });

    res.fluxIn = r.pyramid().flux();
    res.fluxOut.assign(nc, 0.0);
    for (int j = 0; j < out.height; ++j)
        for (int k = 0; k < nc; ++k) res.fluxOut[k] += rowFluxes[static_cast<size_t>(j) * nc + k];
    res.relativeFluxDifference = relativeFluxDifference(res.fluxIn, res.fluxOut);
    return res;
}

}  // namespace envmap
