#include <envmap/analysis/heatmap.h>
#include <envmap/analysis/report.h>
#include <envmap/core/error.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

namespace envmap {
namespace {

std::string fmt(const char* f, double v) {
    char buf[64];
    std::snprintf(buf, sizeof buf, f, v);
    return buf;
}

std::string htmlEscape(const std::string& s) {
    std::string o;
    for (char c : s) {
        if (c == '<')
            o += "&lt;";
        else if (c == '>')
            o += "&gt;";
        else if (c == '&')
            o += "&amp;";
        else
            o += c;
    }
    return o;
}

// Solid angles of the interior texels, sorted, divided by their mean.
std::vector<double> normalizedSolidAngles(const Layout& L, int threads) {
    const Image q = quantityImage(L, Quantity::SolidAngle, threads);
    std::vector<double> v;
    for (float x : q.pixels)
        if (x > 0) v.push_back(x);
    std::sort(v.begin(), v.end());
    double mean = 0;
    for (double x : v) mean += x;
    mean /= std::max<size_t>(1, v.size());
    for (double& x : v) x /= mean;
    return v;
}

// The cumulative distribution of normalized solid angle per layout: x = solid angle / mean
// on a log axis, y = fraction of texels at or below it.
std::string cdfSvg(const std::vector<std::pair<std::string, std::vector<double>>>& series) {
    const int W = 860, H = 420, L = 70, R = 290, T = 20, B = 50;
    double xlo = 1, xhi = 1;
    for (const auto& [name, v] : series)
        if (!v.empty()) xlo = std::min(xlo, v.front()), xhi = std::max(xhi, v.back());
    xlo = std::pow(10, std::floor(std::log10(std::max(xlo, 1e-6)) * 2) / 2);
    xhi = std::pow(10, std::ceil(std::log10(std::max(xhi, 1.0001)) * 2) / 2);
    auto X = [&](double x) {
        return L + (W - L - R) * (std::log10(x) - std::log10(xlo)) /
                       (std::log10(xhi) - std::log10(xlo));
    };
    auto Y = [&](double y) { return T + (H - T - B) * (1 - y); };
    static const char* colours[] = {"#1f77b4", "#ff7f0e", "#2ca02c", "#d62728",
                                    "#9467bd", "#8c564b", "#e377c2", "#7f7f7f"};
    std::ostringstream s;
    s << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << W << "\" height=\"" << H
      << "\" viewBox=\"0 0 " << W << " " << H << "\" font-family=\"sans-serif\" font-size=\"12\">\n"
      << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
    for (double d = std::log10(xlo); d <= std::log10(xhi) + 1e-9; d += 0.5) {
        const double x = X(std::pow(10, d));
        s << "<line x1=\"" << x << "\" y1=\"" << T << "\" x2=\"" << x << "\" y2=\"" << H - B
          << "\" stroke=\"#ddd\"/>\n<text x=\"" << x << "\" y=\"" << H - B + 16
          << "\" text-anchor=\"middle\">" << fmt("%.3g", std::pow(10, d)) << "</text>\n";
    }
    for (int k = 0; k <= 4; ++k) {
        const double y = Y(k / 4.0);
        s << "<line x1=\"" << L << "\" y1=\"" << y << "\" x2=\"" << W - R << "\" y2=\"" << y
          << "\" stroke=\"#ddd\"/>\n<text x=\"" << L - 6 << "\" y=\"" << y + 4
          << "\" text-anchor=\"end\">" << fmt("%.2f", k / 4.0) << "</text>\n";
    }
    s << "<text x=\"" << (L + W - R) / 2 << "\" y=\"" << H - 12
      << "\" text-anchor=\"middle\">texel solid angle / mean (log scale)</text>\n"
      << "<text transform=\"translate(16," << (T + H - B) / 2
      << ") rotate(-90)\" text-anchor=\"middle\">fraction of texels</text>\n";
    for (size_t k = 0; k < series.size(); ++k) {
        const auto& [name, v] = series[k];
        if (v.empty()) continue;
        const char* c = colours[k % 8];
        s << "<polyline fill=\"none\" stroke=\"" << c << "\" stroke-width=\"2\" points=\"";
        const int n = 300;
        // A constant (equal-area) distribution is a step at 1.
        s << X(v.front()) << "," << Y(0) << " ";
        for (int t = 0; t <= n; ++t) {
            const size_t idx = std::min(v.size() - 1, static_cast<size_t>(t * (v.size() - 1) / n));
            s << X(std::max(v[idx], xlo)) << "," << Y(double(idx + 1) / v.size()) << " ";
        }
        s << "\"/>\n<rect x=\"" << W - R + 16 << "\" y=\"" << T + 18 * k << "\" width=\"14\" "
          << "height=\"10\" fill=\"" << c << "\"/><text x=\"" << W - R + 36 << "\" y=\""
          << T + 18 * k + 10 << "\">" << htmlEscape(name) << "</text>\n";
    }
    s << "</svg>\n";
    return s.str();
}

ReportFile picture(const std::string& name, const Image& values, const std::string& title) {
    HeatmapOptions ho;
    ho.title = title;
    ho.maxSide = 640;
    ReportFile f;
    f.name = name;
    f.picture = renderHeatmap(values, ho);
    return f;
}

}  // namespace

int sizeForTexelBudget(LayoutKind kind, long long budget) {
    const LayoutSpec probe = LayoutSpec::withSize(kind, 64);
    const double perSize2 = double(probe.width) * probe.height / (64.0 * 64.0);
    int n = std::max(1, static_cast<int>(std::lround(std::sqrt(budget / perSize2))));
    for (int d = 0; d < 64; ++d)  // the nearest size the layout accepts
        for (int m : {n - d, n + d}) {
            if (m < 2) continue;
            try {
                makeLayout(LayoutSpec::withSize(kind, m));
                return m;
            } catch (const Error&) {
            }
        }
    throw Error(ErrorKind::Usage, std::string("no size of ") + layoutName(kind) + " fits");
}

Report makeReport(const ReportOptions& o) {
    const std::vector<LayoutKind> kinds = o.layouts.empty() ? allLayoutKinds() : o.layouts;
    Report report;
    std::vector<ReportEntry>& entries = report.entries;
    std::vector<std::pair<std::string, std::vector<double>>> cdf;
    for (LayoutKind k : kinds) {
        auto L = makeLayout(LayoutSpec::withSize(k, sizeForTexelBudget(k, o.texelBudget)));
        ReportEntry e;
        e.analysis = analyzeLayout(*L, o.threads);
        const std::string base = layoutName(k);
        const struct {
            Quantity q;
            const char* title;
        } shown[] = {{Quantity::SolidAngle, "texel solid angle (sr)"},
                     {Quantity::Anisotropy, "anisotropy (singular value ratio)"}};
        for (const auto& s : shown) {
            const std::string stem = base + "_" + quantityName(s.q);
            report.files.push_back(
                picture(stem + ".png", quantityImage(*L, s.q, o.threads), base + ": " + s.title));
            report.files.push_back(picture(stem + "_sphere.png",
                                           quantityOnSphere(*L, s.q, 640, o.threads),
                                           base + " on the sphere: " + s.title));
            e.pictures.push_back(stem + ".png");
            e.pictures.push_back(stem + "_sphere.png");
        }
        cdf.emplace_back(L->spec().describe(), normalizedSolidAngles(*L, o.threads));
        entries.push_back(std::move(e));
    }
    report.files.push_back({"solid_angle_cdf.svg", Image(), cdfSvg(cdf)});

    std::ostringstream h;
    h << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n"
      << "<title>envmap layout analysis</title>\n<style>body{font-family:sans-serif;margin:2em;"
      << "background:#fafafa}table{border-collapse:collapse}td,th{border:1px solid #ccc;"
      << "padding:4px 8px;text-align:right}th{background:#eee}td:first-child{text-align:left}"
      << "img{max-width:100%;margin:4px}</style></head><body>\n"
      << "<h1>Layout analysis at about " << o.texelBudget << " texels</h1>\n"
      << "<p>Statistics over the texels wholly inside each layout's valid region, from exact "
      << "texel solid angles and analytic Jacobians (<code>envmap analyze</code>).</p>\n"
      << "<table id=\"analysis\"><tr><th>layout</th><th>image</th><th>texels</th>"
      << "<th>used fraction</th><th>solid angle max/min</th><th>resolution best (deg)</th>"
      << "<th>median (deg)</th><th>worst (deg)</th><th>worst / equal-area ideal</th>"
      << "<th>anisotropy median</th><th>anisotropy max</th></tr>\n";
    for (const ReportEntry& e : entries) {
        const LayoutAnalysis& a = e.analysis;
        h << "<tr><td>" << layoutName(a.spec.kind) << "</td><td>" << a.spec.width << "x"
          << a.spec.height << "</td><td>" << a.texels << "</td><td>" << fmt("%.4f", a.usedFraction)
          << "</td><td>" << fmt("%.4f", a.solidAngle.maxOverMin) << "</td><td>"
          << fmt("%.5f", a.resolutionDeg.best) << "</td><td>" << fmt("%.5f", a.resolutionDeg.median)
          << "</td><td>" << fmt("%.5f", a.resolutionDeg.worst) << "</td><td>"
          << fmt("%.4f", a.resolutionDeg.worstOverIdeal) << "</td><td>"
          << fmt("%.4f", a.anisotropy.median) << "</td><td>" << fmt("%.4f", a.anisotropy.max)
          << "</td></tr>\n";
    }
    h << "</table>\n<h2>Cumulative distribution of texel solid angle</h2>\n"
      << "<img src=\"solid_angle_cdf.svg\" alt=\"solid angle CDF\">\n";
    for (const ReportEntry& e : entries) {
        h << "<h2>" << htmlEscape(e.analysis.spec.describe()) << "</h2>\n";
        for (const std::string& p : e.pictures)
            h << "<img src=\"" << p << "\" alt=\"" << p << "\">\n";
    }
    h << "</body></html>\n";
    report.files.push_back({"index.html", Image(), h.str()});
    return report;
}

}  // namespace envmap
