#include <envmap/core/error.h>
#include <envmap/core/parallel.h>
#include <envmap/core/resample/exact_gather.h>
#include <envmap/core/resample/texel_grid.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>

namespace envmap::resampling {
namespace {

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

}  // namespace

void gather(const Image& src, const Layout& from, const Layout& to, std::vector<GridSymmetry> syms,
            bool areaFilter, int threads, const std::function<void(int, int)>& progress,
            Image& out) {
    const AreaGather ag(src, from, to, std::move(syms), areaFilter);
    const int blockRows = 8, blocks = (to.height() + blockRows - 1) / blockRows;
    std::atomic<int> next{0};
    parallelFor(threads, threads, [&](int) {
        AreaGather::Cache cache(src.channels);
        for (int b; (b = next++) < blocks;) {
            const int j0 = b * blockRows, j1 = std::min(to.height(), j0 + blockRows);
            ag.rows(j0, j1, out, cache);
            progress(j1 - j0, to.height());
        }
    });
}

}  // namespace envmap::resampling
