#include <envmap/core/resample/grid_symmetry.h>

#include <cmath>

namespace envmap::resampling {
namespace {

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

}  // namespace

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

}  // namespace envmap::resampling
