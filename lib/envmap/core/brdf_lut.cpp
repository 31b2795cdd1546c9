#include <envmap/core/brdf_lut.h>
#include <envmap/core/detail/name_table.h>
#include <envmap/core/error.h>
#include <envmap/core/parallel.h>
#include <envmap/core/vec.h>

#include <algorithm>
#include <cmath>

namespace envmap {
namespace {

constexpr Named<SmithVisibility> kVisibilities[] = {
    {SmithVisibility::Separable, "separable", {"karis", "schlick-smith"}},
    {SmithVisibility::HeightCorrelated, "height-correlated", {"heitz", "correlated"}},
};

// Gauss-Legendre nodes and weights on [-1, 1]: the roots of P_n by Newton's iteration from
// Tricomi's initial guesses, weights 2 / ((1 - x^2) P_n'(x)^2) (Abramowitz and Stegun 25.4.29).
struct GaussLegendre {
    std::vector<double> x, w;
    explicit GaussLegendre(int n) : x(n), w(n) {
        for (int i = 0; i < n; ++i) {
            double z = std::cos(kPi * (i + 0.75) / (n + 0.5)), dp = 0;
            for (int it = 0; it < 100; ++it) {
                double p0 = 1, p1 = z;
                for (int k = 2; k <= n; ++k) {
                    const double p2 = ((2 * k - 1) * z * p1 - (k - 1) * p0) / k;
                    p0 = p1, p1 = p2;
                }
                dp = n * (z * p1 - p0) / (z * z - 1);
                const double dz = p1 / dp;
                z -= dz;
                if (std::abs(dz) < 1e-15) break;
            }
            x[i] = z;
            w[i] = 2 / ((1 - z * z) * dp * dp);
        }
    }
};

// Gauss-Legendre points per azimuth panel and per panel of t (below): converged to 2e-6
// against twice as many (measured over a 32 x 32 table, both visibilities).
constexpr int kPhiPoints = 24, kTPoints = 8;

SplitSum integrate(double nv, double r, SmithVisibility vis, const GaussLegendre& glPhi,
                   const GaussLegendre& glT) {
    const double alpha = r * r, a2 = alpha * alpha, k = alpha / 2;
    const double c = std::clamp(nv, 1e-6, 1.0), s = std::sqrt(std::max(0.0, 1 - c * c));
    const Vec3 v{s, 0, c};
    // The sample's weight W (see brdf_lut.h) at n.l, n.h, v.h.
    auto weight = [&](double nl, double nh, double vh) {
        if (vis == SmithVisibility::Separable) {
            const double g = (c / (c * (1 - k) + k)) * (nl / (nl * (1 - k) + k));
            return g * vh / (nh * c);
        }
        const double lv = nl * std::sqrt(c * c * (1 - a2) + a2),
                     ll = c * std::sqrt(nl * nl * (1 - a2) + a2);
        return 4 * (0.5 / (lv + ll)) * nl * vh / nh;
    };
    // phi over [0, pi] (the integrand is even in phi), on panels that isolate the turn of
    // theta_max near pi / 2 at grazing views.
    const double turn = std::clamp(8 * c / std::max(s, 1e-12), 1e-9, kPi / 4);
    const double edges[4] = {0, kPi / 2 - turn, kPi / 2 + turn, kPi};
    double A = 0, B = 0;
    for (int p = 0; p < 3; ++p) {
        const double p0 = edges[p], half = (edges[p + 1] - edges[p]) / 2;
        for (size_t a = 0; a < glPhi.x.size(); ++a) {
            const double phi = p0 + half * (glPhi.x[a] + 1), wphi = half * glPhi.w[a];
            const double cp = std::cos(phi), sp = std::sin(phi);
            // theta_h runs to where l leaves the hemisphere. In t = tan(theta_h) / alpha,
            // GGX's sampling variable is u1 = t^2 / (1 + t^2), du1 = 2 t / (1 + t^2)^2 dt,
            // the same peak for every alpha: panels [0, 1/2], then each 4 times the last,
            // up to t_max (beyond 10^6 lies 10^-12 of the measure).
            const double thetaMax = 0.5 * std::atan2(c, -s * cp);
            const double tMax = std::min(std::tan(thetaMax) / alpha, 1e6);
            double inner = 0, innerB = 0;
            for (double t0 = 0, t1 = std::min(0.5, tMax); t0 < tMax;
                 t0 = t1, t1 = std::min(4 * t1, tMax)) {
                const double th = (t1 - t0) / 2;
                for (size_t b = 0; b < glT.x.size(); ++b) {
                    const double t = t0 + th * (glT.x[b] + 1), q = 1 + t * t;
                    const double wt = th * glT.w[b] * 2 * t / (q * q);
                    const double tanH = alpha * t, ch = 1 / std::sqrt(1 + tanH * tanH),
                                 sh = tanH * ch;
                    const Vec3 h{sh * cp, sh * sp, ch};
                    const double vh = dot(v, h), nl = 2 * vh * ch - c;
                    if (nl <= 0 || vh <= 0) continue;
                    const double W = weight(nl, ch, vh), fc = std::pow(1 - vh, 5);
                    inner += wt * (1 - fc) * W;
                    innerB += wt * fc * W;
                }
            }
            A += wphi * inner;
            B += wphi * innerB;
        }
    }
    // The sampling square's measure: du2 = dphi / (2 pi), doubled for phi in [pi, 2 pi].
    return {A / kPi, B / kPi};
}

}  // namespace

const char* smithVisibilityName(SmithVisibility v) {
    return nameIn(kVisibilities, v);
}
std::optional<SmithVisibility> parseSmithVisibility(const std::string& name) {
    return parseIn(kVisibilities, name);
}
std::vector<std::string> smithVisibilityNames() {
    return namesIn(kVisibilities);
}

SplitSum splitSumTerms(double nv, double roughness, SmithVisibility visibility) {
    if (!(nv > 0 && nv <= 1) || !(roughness > 0 && roughness <= 1))
        throw Error(ErrorKind::Usage, "n.v and roughness must be in (0, 1]");
    return integrate(nv, roughness, visibility, GaussLegendre(kPhiPoints), GaussLegendre(kTPoints));
}

Image brdfLut(const BrdfLutOptions& o) {
    if (o.size < 1) throw Error(ErrorKind::Usage, "the table's size must be positive");
    const GaussLegendre glPhi(kPhiPoints), glT(kTPoints);
    Image img(o.size, o.size, 3, {"R", "G", "B"});
    parallelFor(o.size, o.threads, [&](int j) {
        const double r = (j + 0.5) / o.size;
        for (int i = 0; i < o.size; ++i) {
            const SplitSum t = integrate((i + 0.5) / o.size, r, o.visibility, glPhi, glT);
            float* p = img.at(i, j);
            p[0] = static_cast<float>(t.scale);
            p[1] = static_cast<float>(t.bias);
            p[2] = static_cast<float>(t.scale + t.bias);
        }
    });
    return img;
}

}  // namespace envmap
