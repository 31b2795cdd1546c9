#include <envmap/analysis/compare.h>
#include <envmap/core/detail/name_table.h>
#include <envmap/core/error.h>
#include <envmap/core/flux.h>
#include <envmap/core/resample.h>
#include <envmap/io/image_io.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <sstream>

namespace envmap {
namespace {

// Valid texels of a layout (positive solid angle), for sizing the grid.
double usedTexels(const Layout& L) {
    double n = 0;
    std::vector<double> om(L.width());
    for (int j = 0; j < L.height(); ++j) {
        L.rowSolidAngles(j, om.data());
        for (double w : om) n += w > 0;
    }
    return n;
}

constexpr Named<CompareMetric> kMetrics[] = {
    {CompareMetric::RelativeRmse, "rel-rmse"},
    {CompareMetric::RelativeRmseWithoutPeaks, "rel-rmse-without-peaks"},
    {CompareMetric::ToneMappedRmse, "tonemapped-rmse"},
};

double toneMapped(double x) {
    return x / (1 + std::abs(x));
}

}  // namespace

const char* compareMetricName(CompareMetric m) {
    return nameIn(kMetrics, m);
}
std::optional<CompareMetric> parseCompareMetric(const std::string& name) {
    return parseIn(kMetrics, name);
}
std::vector<std::string> compareMetricNames() {
    return namesIn(kMetrics);
}

double Comparison::worstRelRmse() const {
    return worst(CompareMetric::RelativeRmse);
}

double Comparison::worst(CompareMetric m) const {
    double w = 0;
    for (const auto& c : channels)
        w = std::max(w, m == CompareMetric::RelativeRmse               ? c.relRmse
                        : m == CompareMetric::RelativeRmseWithoutPeaks ? c.relRmseWithoutPeaks
                                                                       : c.toneMappedRmse);
    return w;
}

bool Comparison::peaksDominate() const {
    return std::any_of(channels.begin(), channels.end(),
                       [](const ChannelComparison& c) { return c.peakShare > 0.5; });
}

Comparison compareMaps(const Image& a, const Layout& la, const Image& b, const Layout& lb,
                       const CompareOptions& o) {
    const int nc = std::min(a.channels, b.channels);
    if (nc <= 0) throw Error(ErrorKind::Usage, "the maps share no channel");
    Comparison c;
    c.a = la.spec();
    c.b = lb.spec();
    // Twice the finer map's texel count: every texel of either map is seen by about two
    // samples, so the comparison resolves both. Capped at 2048^2 (4M directions).
    c.gridSize = o.gridSize > 0 ? o.gridSize
                                : std::clamp(static_cast<int>(std::ceil(std::sqrt(
                                                 2 * std::max(usedTexels(la), usedTexels(lb))))),
                                             16, 2048);
    c.gridSize += c.gridSize % 2;  // the equal-area octahedral square needs an even side
    auto grid = makeLayout(LayoutSpec::withSize(LayoutKind::EqualAreaOctahedral, c.gridSize));
    ResampleOptions ro;
    ro.threads = o.threads;
    if (o.progress) ro.progress = [&o](double f) { o.progress(0.5 * f); };
    const Image ga = resample(a, la, *grid, ro).image;
    if (o.progress) ro.progress = [&o](double f) { o.progress(0.5 + 0.5 * f); };
    const Image gb = resample(b, lb, *grid, ro).image;
    const std::vector<double> fa = computeFlux(a, la, o.threads),
                              fb = computeFlux(b, lb, o.threads);

    const size_t n = static_cast<size_t>(grid->width()) * grid->height();
    c.difference =
        Image(grid->width(), grid->height(), nc,
              std::vector<std::string>(a.channelNames.begin(), a.channelNames.begin() + nc));
    for (int k = 0; k < nc; ++k) {
        ChannelComparison ch;
        ch.name = a.channelNames[k];
        double se = 0, sa = 0, peak = 0;
        size_t worst = 0;
        for (size_t t = 0; t < n; ++t) {
            const double va = ga.pixels[t * ga.channels + k], vb = gb.pixels[t * gb.channels + k];
            const double e = vb - va;
            c.difference.pixels[t * nc + k] = static_cast<float>(e);
            se += e * e;
            sa += va * va;
            peak = std::max(peak, va);
            if (std::abs(e) > ch.maxAbs) ch.maxAbs = std::abs(e), worst = t;
        }
        ch.rmse = std::sqrt(se / n);
        ch.relRmse = sa > 0 ? std::sqrt(se / sa) : (se > 0 ? HUGE_VAL : 0.0);
        // The peaks: the brightest kPeakFraction of the (equal-area) directions by A.
        {
            std::vector<float> values(n);
            for (size_t t = 0; t < n; ++t) values[t] = ga.pixels[t * ga.channels + k];
            const size_t peaks = std::max<size_t>(1, static_cast<size_t>(n * kPeakFraction));
            std::nth_element(values.begin(), values.begin() + (n - peaks), values.end());
            const float threshold = values[n - peaks];
            double sePeaks = 0, seRest = 0, saRest = 0, seTone = 0;
            size_t taken = 0;
            for (size_t t = 0; t < n; ++t) {
                const double va = ga.pixels[t * ga.channels + k],
                             vb = gb.pixels[t * gb.channels + k];
                const double e2 = (vb - va) * (vb - va);
                // Ties at the threshold: only as many as the fraction holds.
                if (va > threshold || (va == threshold && taken < peaks)) {
                    sePeaks += e2;
                    taken += va == threshold;
                } else {
                    seRest += e2;
                    saRest += va * va;
                }
                const double te = toneMapped(vb) - toneMapped(va);
                seTone += te * te;
            }
            ch.peakShare = se > 0 ? sePeaks / se : 0.0;
            ch.relRmseWithoutPeaks =
                saRest > 0 ? std::sqrt(seRest / saRest) : (seRest > 0 ? HUGE_VAL : 0.0);
            ch.toneMappedRmse = std::sqrt(seTone / n);
        }
        ch.peak = o.peak > 0 ? o.peak : peak;
        ch.psnr = ch.rmse > 0 ? 20 * std::log10(ch.peak / ch.rmse) : HUGE_VAL;
        const int wi = static_cast<int>(worst % grid->width()),
                  wj = static_cast<int>(worst / grid->width());
        grid->direction({wi + 0.5, wj + 0.5}, &ch.maxDirection);
        ch.fluxA = fa[k];
        ch.fluxB = fb[k];
        ch.fluxRatio = fa[k] != 0 ? fb[k] / fa[k] : (fb[k] == 0 ? 1.0 : HUGE_VAL);
        c.channels.push_back(ch);
    }
    return c;
}

Comparison roundTrip(const Image& img, const Layout& layout, const LayoutSpec& via,
                     const CompareOptions& o) {
    auto mid = makeLayout(via);
    ResampleOptions ro;
    ro.threads = o.threads;
    // Progress: there, back, then the comparison's own two resamples, a quarter each.
    if (o.progress) ro.progress = [&o](double f) { o.progress(0.25 * f); };
    const Image there = resample(img, layout, *mid, ro).image;
    if (o.progress) ro.progress = [&o](double f) { o.progress(0.25 + 0.25 * f); };
    const Image back = resample(there, *mid, layout, ro).image;
    CompareOptions rest = o;
    if (o.progress) rest.progress = [&o](double f) { o.progress(0.5 + 0.5 * f); };
    Comparison c = compareMaps(img, layout, back, layout, rest);
    c.via = via;
    return c;
}

Image differenceLatLong(const Comparison& c, int width, int threads) {
    auto grid = makeLayout(LayoutSpec::withSize(LayoutKind::EqualAreaOctahedral, c.gridSize));
    auto ll = makeLayout(LayoutSpec::withSize(LayoutKind::LatLong, width / 2));
    ResampleOptions ro;
    ro.threads = threads;
    return resample(c.difference, *grid, *ll, ro).image;
}

std::string toJson(const Comparison& c) {
    nlohmann::ordered_json j;
    j["a"] = c.a.describe();
    j["b"] = c.b.describe();
    if (c.via) j["via"] = c.via->describe();
    j["grid"] = {{"layout", "octahedral-equal-area"},
                 {"size", c.gridSize},
                 {"directions", static_cast<long long>(c.gridSize) * c.gridSize}};
    j["channels"] = nlohmann::ordered_json::array();
    auto num = [](double v) {  // JSON has no infinity: null stands for it
        return std::isfinite(v) ? nlohmann::ordered_json(v) : nlohmann::ordered_json();
    };
    for (const auto& ch : c.channels)
        j["channels"].push_back(
            {{"name", ch.name},
             {"rmse", ch.rmse},
             {"relative_rmse", num(ch.relRmse)},
             {"psnr_db", num(ch.psnr)},
             {"peak", ch.peak},
             {"max_abs_error", ch.maxAbs},
             {"max_abs_error_direction", {ch.maxDirection.x, ch.maxDirection.y, ch.maxDirection.z}},
             {"flux_a", ch.fluxA},
             {"flux_b", ch.fluxB},
             {"flux_ratio", num(ch.fluxRatio)},
             {"peak_fraction", kPeakFraction},
             {"peak_share_of_squared_error", ch.peakShare},
             {"relative_rmse_without_peaks", num(ch.relRmseWithoutPeaks)},
             {"tonemapped_rmse", ch.toneMappedRmse}});
    j["worst_relative_rmse"] = num(c.worstRelRmse());
    j["worst_relative_rmse_without_peaks"] = num(c.worst(CompareMetric::RelativeRmseWithoutPeaks));
    j["worst_tonemapped_rmse"] = num(c.worst(CompareMetric::ToneMappedRmse));
    j["peaks_dominate"] = c.peaksDominate();
    return j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace);
}

std::string toText(const Comparison& c) {
    std::ostringstream s;
    char buf[512];
    s << "A: " << c.a.describe() << "\n";
    if (c.via)
        s << "B: A converted to " << c.via->describe() << " and back\n";
    else
        s << "B: " << c.b.describe() << "\n";
    std::snprintf(buf, sizeof buf, "sampled on %d x %d equal-area directions\n", c.gridSize,
                  c.gridSize);
    s << buf;
    std::snprintf(buf, sizeof buf, "  %-8s %11s %11s %9s %11s %-24s %11s %11s %9s\n", "channel",
                  "rmse", "rel. rmse", "psnr dB", "max |B-A|", "at direction", "flux A", "flux B",
                  "B/A");
    s << buf;
    for (const auto& ch : c.channels) {
        char dir[64];
        std::snprintf(dir, sizeof dir, "(%.3f, %.3f, %.3f)", ch.maxDirection.x, ch.maxDirection.y,
                      ch.maxDirection.z);
        std::snprintf(buf, sizeof buf,
                      "  %-8s %11.4e %11.4e %9.2f %11.4e %-24s %11.5g %11.5g %9.6f\n",
                      ch.name.c_str(), ch.rmse, ch.relRmse, ch.psnr, ch.maxAbs, dir, ch.fluxA,
                      ch.fluxB, ch.fluxRatio);
        s << buf;
    }
    std::snprintf(buf, sizeof buf, "  %-8s %24s %22s %17s\n", "channel", "rel. rmse without peaks",
                  "peaks' share of error", "tone-mapped rmse");
    s << buf;
    for (const auto& ch : c.channels) {
        std::snprintf(buf, sizeof buf, "  %-8s %24.4e %21.1f%% %17.4e\n", ch.name.c_str(),
                      ch.relRmseWithoutPeaks, 100 * ch.peakShare, ch.toneMappedRmse);
        s << buf;
    }
    if (c.peaksDominate()) {
        std::snprintf(buf, sizeof buf,
                      "note: the brightest %.1f%% of the directions (a sun or a lamp) hold most "
                      "of the squared error, so the plain relative RMSE measures their few "
                      "texels; the rest of the map is off by %.3g (relative RMSE without the "
                      "peaks) and the fluxes tell whether the peaks' energy is kept.\n",
                      100 * kPeakFraction, c.worst(CompareMetric::RelativeRmseWithoutPeaks));
        s << buf;
    }
    return s.str();
}

}  // namespace envmap
