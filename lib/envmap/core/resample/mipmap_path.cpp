#include <envmap/core/detail/footprint.h>
#include <envmap/core/error.h>
#include <envmap/core/flux.h>
#include <envmap/core/parallel.h>
#include <envmap/core/pyramid.h>
#include <envmap/core/resample/mipmap_path.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <limits>

namespace envmap::resampling {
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
          filtered_(opt.filter == Filter::Fast || opt.filter == Filter::Gaussian),
          // The interpolated path places taps inside the texel (the box filter's support,
          // and bilinear's one tap at the centre), and its level k > 0 positions are level-0
          // positions scaled by 2^-k, which holds for centre-sampled sources only.
          interpolated_((opt.filter == Filter::Fast || opt.filter == Filter::Bilinear) &&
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
        if (opt_.filter == Filter::Fast)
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
        if (n == 1 && m == 1 && opt_.filter == Filter::Fast) {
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

}  // namespace

ResampleResult mipMapResample(const Image& src, const Layout& from, const Layout& to,
                              const ResampleOptions& opt, int threads) {
    const int nc = src.channels;
    const Resampler r(src, from, to, opt, threads);
    ResampleResult res;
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

}  // namespace envmap::resampling
