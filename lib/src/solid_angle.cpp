#include "solid_angle.h"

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
    constexpr int kPanels = 4;
    const double pw = (x1 - x0) / kPanels;
    double s = 0;
    for (int p = 0; p < kPanels; ++p) {
        const double px0 = x0 + p * pw, phx = 0.5 * pw, pcx = px0 + phx;
        for (int a = 0; a < 8; ++a) {
            const double x = pcx + phx * kGLx[a];
            if (x * x >= 1.0) continue;
            const double lim = std::sqrt(1.0 - x * x);
            const double ya = std::max(y0, -lim), yb = std::min(y1, lim);
            if (yb <= ya) continue;
            const double hy = 0.5 * (yb - ya), cy = 0.5 * (yb + ya);
            double col = 0;
            for (int b = 0; b < 8; ++b) {
                double y = cy + hy * kGLx[b];
                col += kGLw[b] * density(x * x + y * y);
            }
            s += kGLw[a] * phx * col * hy;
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
    std::call_once(once_, [this] {
        table_.assign(static_cast<size_t>(half_) * half_, 0.0);
        // Fill the canonical octant (a <= b) in parallel over rows; each entry is written
        // by exactly one thread, so the table is the same for any thread count.
        const unsigned nt = std::max(1u, std::thread::hardware_concurrency());
        std::vector<std::thread> pool;
        for (unsigned t = 0; t < nt; ++t)
            pool.emplace_back([this, t, nt] {
                for (int aa = static_cast<int>(t); aa < half_; aa += static_cast<int>(nt))
                    for (int bb = aa; bb < half_; ++bb)
                        table_[static_cast<size_t>(aa) * half_ + bb] = compute_(aa, bb);
            });
        for (auto& th : pool) th.join();
    });
    return table_[static_cast<size_t>(a) * half_ + b];
}

}  // namespace envmap::detail
