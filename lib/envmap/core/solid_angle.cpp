#include <envmap/core/parallel.h>
#include <envmap/core/solid_angle.h>

#include <algorithm>
#include <cmath>
#include <thread>

namespace envmap::detail {
namespace {

// 8-point Gauss-Legendre nodes and weights on [-1, 1] (Abramowitz & Stegun, table 25.4).
constexpr double kGLx[8] = {-0.9602898564975363, -0.7966664774136267, -0.5255324099163290,
                            -0.1834346424956498, 0.1834346424956498,  0.5255324099163290,
                            0.7966664774136267,  0.9602898564975363};
constexpr double kGLw[8] = {0.1012285362903763, 0.2223810344533745, 0.3137066458778873,
                            0.3626837833783620, 0.3626837833783620, 0.3137066458778873,
                            0.2223810344533745, 0.1012285362903763};

double minR2(double x0, double x1, double y0, double y1) {
    double cx = std::clamp(0.0, x0, x1), cy = std::clamp(0.0, y0, y1);
    return cx * cx + cy * cy;
}
double maxR2(double x0, double x1, double y0, double y1) {
    double fx = std::max(std::abs(x0), std::abs(x1)), fy = std::max(std::abs(y0), std::abs(y1));
    return fx * fx + fy * fy;
}

}  // namespace

double integrateRadialOverRectInDisc(double x0, double x1, double y0, double y1,
                                     const std::function<double(double)>& density) {
    if (minR2(x0, x1, y0, y1) >= 1.0) return 0.0;
    const double hx = 0.5 * (x1 - x0), cx = 0.5 * (x1 + x0);
    if (maxR2(x0, x1, y0, y1) <= 1.0) {
        const double hy = 0.5 * (y1 - y0), cy = 0.5 * (y1 + y0);
        double s = 0;
        for (int a = 0; a < 8; ++a) {
            double x = cx + hx * kGLx[a];
            double row = 0;
            for (int b = 0; b < 8; ++b) {
                double y = cy + hy * kGLx[b];
                row += kGLw[b] * density(x * x + y * y);
            }
            s += kGLw[a] * row;
        }
        return s * hx * hy;
    }
    // Rim rectangle: the inner integral's limits switch between the rectangle's edges and
    // the circle at x = +-sqrt(1 - y^2) for y = y0, y1; split there so every piece is
    // smooth, and use a cosine substitution near x = +-1 where the chord length has a
    // square-root endpoint.
    std::vector<double> cuts{x0, x1};
    for (double y : {y0, y1})
        if (y * y < 1.0)
            for (double sx : {-1.0, 1.0}) {
                const double c = sx * std::sqrt(1.0 - y * y);
                if (c > x0 && c < x1) cuts.push_back(c);
            }
    std::sort(cuts.begin(), cuts.end());
    auto column = [&](double x) {
        if (x * x >= 1.0) return 0.0;
        const double lim = std::sqrt(1.0 - x * x);
        const double ya = std::max(y0, -lim), yb = std::min(y1, lim);
        if (yb <= ya) return 0.0;
        const double hy = 0.5 * (yb - ya), cy = 0.5 * (yb + ya);
        double col = 0;
        for (int b = 0; b < 8; ++b) {
            const double y = cy + hy * kGLx[b];
            col += kGLw[b] * density(x * x + y * y);
        }
        return col * hy;
    };
    double s = 0;
    for (size_t k = 0; k + 1 < cuts.size(); ++k) {
        double a = std::max(cuts[k], -1.0), b = std::min(cuts[k + 1], 1.0);
        if (b <= a) continue;
        // x = cos(t) maps the square-root endpoint at |x| = 1 to a smooth integrand.
        const double ta = std::acos(b), tb = std::acos(a);
        constexpr int kPanels = 2;
        const double pw = (tb - ta) / kPanels;
        for (int p = 0; p < kPanels; ++p) {
            const double ph = 0.5 * pw, pc = ta + p * pw + ph;
            for (int q = 0; q < 8; ++q) {
                const double t = pc + ph * kGLx[q];
                s += kGLw[q] * ph * column(std::cos(t)) * std::sin(t);
            }
        }
    }
    return s;
}

double sphericalPolygonArea(const Vec3* v, int n) {
    double sum = 0;
    for (int k = 1; k + 1 < n; ++k) {
        const Vec3 a = v[0], b = v[k], c = v[k + 1];
        const double num = dot(a, cross(b, c));
        const double den = 1.0 + dot(a, b) + dot(b, c) + dot(c, a);
        sum += 2.0 * std::atan2(num, den);
    }
    return std::abs(sum);
}

Polygon2 clipHalfPlane(const Polygon2& poly, double a, double b, double c) {
    Polygon2 out;
    const size_t n = poly.pts.size();
    for (size_t k = 0; k < n; ++k) {
        const Vec2 p = poly.pts[k], q = poly.pts[(k + 1) % n];
        const double fp = a * p.x + b * p.y - c, fq = a * q.x + b * q.y - c;
        if (fp <= 0) out.pts.push_back(p);
        if ((fp < 0 && fq > 0) || (fp > 0 && fq < 0)) {
            const double t = fp / (fp - fq);
            out.pts.push_back({p.x + t * (q.x - p.x), p.y + t * (q.y - p.y)});
        }
    }
    return out;
}

SymmetricTexelCache::SymmetricTexelCache(int n, std::function<double(int, int)> compute)
    : n_(n), half_((n + 1) / 2), compute_(std::move(compute)) {}

double SymmetricTexelCache::get(int i, int j) const {
    int a = std::min(i, n_ - 1 - i), b = std::min(j, n_ - 1 - j);
    if (a > b) std::swap(a, b);
    if (n_ > kMaxCachedSide) return compute_(a, b);
    fill();
    return table_[static_cast<size_t>(a) * half_ + b];
}

void SymmetricTexelCache::row(int j, double* out) const {
    if (n_ > kMaxCachedSide) {
        for (int i = 0; i < n_; ++i) out[i] = get(i, j);
        return;
    }
    fill();
    const int b = std::min(j, n_ - 1 - j);
    // Columns a < b read the table's column b, a >= b its row b; the face's right half
    // mirrors the left.
    for (int a = 0; a < half_; ++a) {
        const double v = a < b ? table_[static_cast<size_t>(a) * half_ + b]
                               : table_[static_cast<size_t>(b) * half_ + a];
        out[a] = v;
        out[n_ - 1 - a] = v;
    }
}

void SymmetricTexelCache::fill() const {
    std::call_once(once_, [this] {
        table_.assign(static_cast<size_t>(half_) * half_, 0.0);
        // Fill the canonical octant (a <= b) in parallel over rows; each entry is written
        // by exactly one thread, so the table is the same for any thread count.
        parallelFor(half_, 0, [this](int aa) {
            for (int bb = aa; bb < half_; ++bb)
                table_[static_cast<size_t>(aa) * half_ + bb] = compute_(aa, bb);
        });
    });
}

}  // namespace envmap::detail
