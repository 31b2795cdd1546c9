#include <envmap/analysis/analysis.h>
#include <envmap/core/detail/name_table.h>
#include <envmap/core/error.h>
#include <envmap/core/parallel.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <sstream>

namespace envmap {
namespace {

constexpr double kDeg = 180.0 / 3.14159265358979323846;

// Ratio of the singular values of the 3x2 Jacobian: sqrt of the eigenvalue ratio of J^T J.
double anisotropyOf(const Jacobian& j) {
    const double a = dot(j.dx, j.dx), b = dot(j.dx, j.dy), c = dot(j.dy, j.dy);
    const double mean = 0.5 * (a + c), d = std::sqrt(0.25 * (a - c) * (a - c) + b * b);
    const double lmax = mean + d, lmin = mean - d;
    return lmin > 0 ? std::sqrt(lmax / lmin) : HUGE_VAL;
}

// Fraction of texel (i, j)'s square inside the valid region, from 8x8 samples.
double insideFraction(const Layout& L, int i, int j) {
    int in = 0;
    for (int b = 0; b < 8; ++b)
        for (int a = 0; a < 8; ++a) in += L.inside({i + (a + 0.5) / 8, j + (b + 0.5) / 8});
    return in / 64.0;
}

double median(std::vector<double>& v) {
    if (v.empty()) return 0;
    const size_t mid = v.size() / 2;
    std::nth_element(v.begin(), v.begin() + mid, v.end());
    return v[mid];
}

struct RowStats {
    long long used = 0, interior = 0;
    double inside = 0, sum = 0;
    TexelAt minAt{HUGE_VAL, 0, 0, {}}, maxAt{-HUGE_VAL, 0, 0, {}}, anisoAt{-HUGE_VAL, 0, 0, {}};
    std::vector<double> omega, aniso;
};

TexelAt at(const Layout& L, double v, int i, int j) {
    TexelAt t{v, i, j, {}};
    if (!L.direction({i + 0.5, j + 0.5}, &t.direction))
        t.direction = L.extendedDirection({i + 0.5, j + 0.5}, L.chart({i + 0.5, j + 0.5}));
    return t;
}

}  // namespace

namespace {
constexpr Named<Quantity> kQuantities[] = {{Quantity::SolidAngle, "solid-angle"},
                                           {Quantity::Anisotropy, "anisotropy"},
                                           {Quantity::Resolution, "resolution"}};
}  // namespace

const char* quantityName(Quantity q) {
    return nameIn(kQuantities, q);
}
std::optional<Quantity> parseQuantity(const std::string& name) {
    return parseIn(kQuantities, name);
}
std::vector<std::string> quantityNames() {
    return namesIn(kQuantities);
}

const char* quantityUnit(Quantity q) {
    return q == Quantity::SolidAngle ? "sr" : q == Quantity::Resolution ? "deg" : "";
}

LayoutAnalysis analyzeLayout(const Layout& L, int threads) {
    const int w = L.width(), h = L.height();
    std::vector<RowStats> rows(h);
    parallelFor(h, threads, [&](int j) {
        RowStats& r = rows[j];
        std::vector<double> om(w);
        L.rowSolidAngles(j, om.data());
        for (int i = 0; i < w; ++i) {
            if (!(om[i] > 0)) continue;
            ++r.used;
            if (L.texelPartial(i, j)) {
                r.inside += insideFraction(L, i, j);
                continue;
            }
            r.inside += 1;
            ++r.interior;
            r.sum += om[i];
            r.omega.push_back(om[i]);
            if (om[i] < r.minAt.value) r.minAt = {om[i], i, j, {}};
            if (om[i] > r.maxAt.value) r.maxAt = {om[i], i, j, {}};
            const double an = anisotropyOf(L.jacobian({i + 0.5, j + 0.5}));
            r.aniso.push_back(an);
            if (an > r.anisoAt.value) r.anisoAt = {an, i, j, {}};
        }
    });
    LayoutAnalysis a;
    a.spec = L.spec();
    a.texels = static_cast<long long>(w) * h;
    double inside = 0, sum = 0;
    TexelAt mn{HUGE_VAL, 0, 0, {}}, mx{-HUGE_VAL, 0, 0, {}}, an{-HUGE_VAL, 0, 0, {}};
    std::vector<double> omega, aniso;
    for (RowStats& r : rows) {  // in row order: the same result for any thread count
        a.usedTexels += r.used;
        a.interiorTexels += r.interior;
        inside += r.inside;
        sum += r.sum;
        if (r.minAt.value < mn.value) mn = r.minAt;
        if (r.maxAt.value > mx.value) mx = r.maxAt;
        if (r.anisoAt.value > an.value) an = r.anisoAt;
        omega.insert(omega.end(), r.omega.begin(), r.omega.end());
        aniso.insert(aniso.end(), r.aniso.begin(), r.aniso.end());
        r = RowStats();
    }
    if (a.interiorTexels == 0)
        throw Error(ErrorKind::Usage,
                    L.spec().describe() + " has no texel wholly inside its region");
    a.wastedTexels = a.texels - a.usedTexels;
    a.usedFraction = inside / static_cast<double>(a.texels);
    a.solidAngle.min = mn.value;
    a.solidAngle.max = mx.value;
    a.solidAngle.mean = sum / static_cast<double>(a.interiorTexels);
    a.solidAngle.maxOverMin = mx.value / mn.value;
    a.solidAngle.minAt = at(L, mn.value, mn.i, mn.j);
    a.solidAngle.maxAt = at(L, mx.value, mx.i, mx.j);
    a.resolutionDeg.best = std::sqrt(mn.value) * kDeg;
    a.resolutionDeg.worst = std::sqrt(mx.value) * kDeg;
    a.resolutionDeg.median = std::sqrt(median(omega)) * kDeg;
    a.resolutionDeg.ideal = std::sqrt(4 * 3.14159265358979323846 / a.usedTexels) * kDeg;
    a.resolutionDeg.worstOverIdeal = a.resolutionDeg.worst / a.resolutionDeg.ideal;
    a.anisotropy.max = an.value;
    a.anisotropy.median = median(aniso);
    a.anisotropy.maxAt = at(L, an.value, an.i, an.j);
    return a;
}

Image quantityImage(const Layout& L, Quantity q, int threads) {
    Image img(L.width(), L.height(), 1, {"Y"});
    parallelFor(L.height(), threads, [&](int j) {
        std::vector<double> om(L.width());
        L.rowSolidAngles(j, om.data());
        for (int i = 0; i < L.width(); ++i) {
            if (!(om[i] > 0) || L.texelPartial(i, j)) continue;
            double v = om[i];
            if (q == Quantity::Resolution) v = std::sqrt(om[i]) * kDeg;
            if (q == Quantity::Anisotropy) v = anisotropyOf(L.jacobian({i + 0.5, j + 0.5}));
            *img.at(i, j) = static_cast<float>(v);
        }
    });
    return img;
}

Image quantityOnSphere(const Layout& L, Quantity q, int width, int threads) {
    const Image values = quantityImage(L, q, threads);
    auto grid = makeLayout(LayoutSpec::withSize(LayoutKind::LatLong, width / 2));
    Image img(grid->width(), grid->height(), 1, {"Y"});
    parallelFor(grid->height(), threads, [&](int j) {
        for (int i = 0; i < grid->width(); ++i) {
            Vec3 d;
            if (!grid->direction({i + 0.5, j + 0.5}, &d)) continue;
            const Vec2 p = L.position(d);
            const int pi = std::clamp(static_cast<int>(p.x), 0, L.width() - 1);
            const int pj = std::clamp(static_cast<int>(p.y), 0, L.height() - 1);
            *img.at(i, j) = *values.at(pi, pj);
        }
    });
    return img;
}

int matchingLayoutSize(LayoutKind kind, const LayoutAnalysis& ref, MatchCriterion c,
                       Convention convention, CubeArrangement arrangement, int threads) {
    const double target =
        c == MatchCriterion::Worst ? ref.resolutionDeg.worst : ref.resolutionDeg.median;
    auto resolution = [&](int n) {
        auto L = makeLayout(LayoutSpec::withSize(kind, n, convention, arrangement));
        const LayoutAnalysis a = analyzeLayout(*L, threads);
        return c == MatchCriterion::Worst ? a.resolutionDeg.worst : a.resolutionDeg.median;
    };
    // Texel angular size falls as 1/size: estimate from a small size, then step to the
    // smallest size that holds (sizes the layout cannot take are skipped).
    auto fits = [&](int n, double* r) {
        try {
            *r = resolution(n);
            return true;
        } catch (const Error&) {
            return false;
        }
    };
    double r0 = 0;
    int n0 = 64;
    while (!fits(n0, &r0)) ++n0;
    int n = std::max(1, static_cast<int>(std::ceil(n0 * r0 / target)));
    double r;
    for (int guard = 0; guard < 64; ++guard, ++n)
        if (fits(n, &r) && r <= target) break;
    // Step down while a smaller size the layout takes still holds.
    for (int m = n - 1, guard = 0; m >= 1 && guard < 64; --m, ++guard) {
        if (!fits(m, &r)) continue;
        if (r > target) break;
        n = m;
    }
    return n;
}

std::string toJson(const LayoutAnalysis& a) {
    nlohmann::ordered_json j;
    auto where = [](const TexelAt& t) {
        return nlohmann::ordered_json{{"value", t.value},
                                      {"texel", {t.i, t.j}},
                                      {"direction", {t.direction.x, t.direction.y, t.direction.z}}};
    };
    j["layout"] = layoutName(a.spec.kind);
    j["description"] = a.spec.describe();
    j["width"] = a.spec.width;
    j["height"] = a.spec.height;
    j["texels"] = a.texels;
    j["used_texels"] = a.usedTexels;
    j["interior_texels"] = a.interiorTexels;
    j["wasted_texels"] = a.wastedTexels;
    j["used_fraction"] = a.usedFraction;
    j["solid_angle"] = {{"min", a.solidAngle.min},
                        {"max", a.solidAngle.max},
                        {"mean", a.solidAngle.mean},
                        {"max_over_min", a.solidAngle.maxOverMin},
                        {"min_at", where(a.solidAngle.minAt)},
                        {"max_at", where(a.solidAngle.maxAt)}};
    j["anisotropy"] = {{"max", a.anisotropy.max},
                       {"median", a.anisotropy.median},
                       {"max_at", where(a.anisotropy.maxAt)}};
    j["resolution_deg"] = {{"best", a.resolutionDeg.best},
                           {"worst", a.resolutionDeg.worst},
                           {"median", a.resolutionDeg.median},
                           {"equal_area_ideal", a.resolutionDeg.ideal},
                           {"worst_over_ideal", a.resolutionDeg.worstOverIdeal}};
    return j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace);
}

std::string toText(const LayoutAnalysis& a) {
    std::ostringstream s;
    char buf[256];
    auto line = [&](const char* label, const std::string& value) {
        std::snprintf(buf, sizeof buf, "  %-26s %s\n", label, value.c_str());
        s << buf;
    };
    auto fmt = [&](const char* f, auto... v) {
        std::snprintf(buf, sizeof buf, f, v...);
        return std::string(buf);
    };
    auto dir = [&](const TexelAt& t) {
        return fmt("texel (%d, %d), direction (%.3f, %.3f, %.3f)", t.i, t.j, t.direction.x,
                   t.direction.y, t.direction.z);
    };
    s << a.spec.describe() << "\n";
    line("texels", fmt("%lld (%lld used, %lld wholly inside, %lld wasted)", a.texels, a.usedTexels,
                       a.interiorTexels, a.wastedTexels));
    line("used fraction of image", fmt("%.4f", a.usedFraction));
    line("solid angle min (sr)", fmt("%.4e at ", a.solidAngle.min) + dir(a.solidAngle.minAt));
    line("solid angle max (sr)", fmt("%.4e at ", a.solidAngle.max) + dir(a.solidAngle.maxAt));
    line("solid angle mean (sr)", fmt("%.4e", a.solidAngle.mean));
    line("solid angle max/min", fmt("%.4f", a.solidAngle.maxOverMin));
    line("resolution best (deg)", fmt("%.5f", a.resolutionDeg.best));
    line("resolution median (deg)", fmt("%.5f", a.resolutionDeg.median));
    line("resolution worst (deg)", fmt("%.5f", a.resolutionDeg.worst));
    line("equal-area ideal (deg)",
         fmt("%.5f (worst / ideal %.4f)", a.resolutionDeg.ideal, a.resolutionDeg.worstOverIdeal));
    line("anisotropy median", fmt("%.4f", a.anisotropy.median));
    line("anisotropy max", fmt("%.4f at ", a.anisotropy.max) + dir(a.anisotropy.maxAt));
    return s.str();
}

}  // namespace envmap
