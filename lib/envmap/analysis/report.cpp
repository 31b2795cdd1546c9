#include <envmap/analysis/heatmap.h>
#include <envmap/analysis/report.h>
#include <envmap/core/error.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iterator>
#include <memory>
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

// Solid angles of the interior texels (a quantityImage of them), sorted, divided by their
// mean.
std::vector<double> normalizedSolidAngles(const Image& q) {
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
    // Layouts with the same distribution (every equal-area one is a step at 1) draw on top
    // of each other: each line has its own dash pattern, and the first drawn are the widest,
    // so that every one shows where they coincide.
    static const char* dashes[] = {"", "10 5", "3 4", "14 4 3 4", "6 3", "1 3", "18 6", "8 3 1 3"};
    for (size_t k = 0; k < series.size(); ++k) {
        const auto& [name, v] = series[k];
        if (v.empty()) continue;
        const char* c = colours[k % 8];
        const double width = std::max(1.5, 6.0 - 0.6 * k);
        const std::string style =
            "fill=\"none\" stroke=\"" + std::string(c) + "\" stroke-width=\"" + fmt("%.1f", width) +
            "\"" +
            (*dashes[k % 8] ? " stroke-dasharray=\"" + std::string(dashes[k % 8]) + "\"" : "");
        s << "<polyline " << style << " points=\"";
        const int n = 300;
        // A constant (equal-area) distribution is a step at 1.
        s << X(v.front()) << "," << Y(0) << " ";
        for (int t = 0; t <= n; ++t) {
            const size_t idx = std::min(v.size() - 1, static_cast<size_t>(t * (v.size() - 1) / n));
            s << X(std::max(v[idx], xlo)) << "," << Y(double(idx + 1) / v.size()) << " ";
        }
        const double ly = T + 20 * k + 6;
        s << "\"/>\n<line x1=\"" << W - R + 12 << "\" y1=\"" << ly << "\" x2=\"" << W - R + 52
          << "\" y2=\"" << ly << "\" " << style << "/><text x=\"" << W - R + 60 << "\" y=\""
          << ly + 4 << "\">" << htmlEscape(name) << "</text>\n";
    }
    s << "</svg>\n";
    return s.str();
}

ReportFile picture(const std::string& name, const Image& values, const std::string& title,
                   double lo, double hi) {
    HeatmapOptions ho;
    ho.title = title;
    ho.maxSide = 640;
    ho.lo = lo;
    ho.hi = hi;
    ReportFile f;
    f.name = name;
    f.picture = renderHeatmap(values, ho);
    return f;
}

// "cube 3x2", "latlong": how the page and the file names tell the entries apart.
std::string entryLabel(const LayoutSpec& s) {
    std::string n = layoutName(s.kind);
    if (s.kind == LayoutKind::Cube) n += std::string(" ") + arrangementName(s.arrangement);
    return n;
}

std::string entryStem(const LayoutSpec& s) {
    std::string n = entryLabel(s);
    std::replace(n.begin(), n.end(), ' ', '_');
    return n;
}

// The heatmaps of each entry: the quantity, in the layout's image and on the sphere.
struct Shown {
    Quantity q;
    const char* title;
    bool sphere;
};
const Shown kShown[] = {{Quantity::SolidAngle, "texel solid angle (sr)", false},
                        {Quantity::SolidAngle, "texel solid angle (sr)", true},
                        {Quantity::Anisotropy, "anisotropy (singular value ratio)", false},
                        {Quantity::Anisotropy, "anisotropy (singular value ratio)", true}};

std::string pictureName(const LayoutSpec& s, const Shown& shown) {
    return entryStem(s) + "_" + quantityName(shown.q) + (shown.sphere ? "_sphere" : "") + ".png";
}

const char* kCdfName = "solid_angle_cdf.svg";

std::string withSeparators(long long n) {
    std::string d = std::to_string(n), o;
    for (size_t k = 0; k < d.size(); ++k) {
        if (k > 0 && (d.size() - k) % 3 == 0) o += ',';
        o += d[k];
    }
    return o;
}

ReportVerdict decide(const std::vector<ReportEntry>& entries, long long budget) {
    ReportVerdict v;
    auto best = [&](auto key) {
        size_t b = 0;
        for (size_t k = 1; k < entries.size(); ++k) {
            const LayoutAnalysis &x = entries[k].analysis, &y = entries[b].analysis;
            if (key(x) < key(y) - 1e-12 ||
                (std::abs(key(x) - key(y)) <= 1e-12 && x.wastedTexels < y.wastedTexels))
                b = k;
        }
        return b;
    };
    v.byWorst = best([](const LayoutAnalysis& a) { return a.resolutionDeg.worst; });
    v.byMedian = best([](const LayoutAnalysis& a) { return a.resolutionDeg.median; });
    const LayoutAnalysis &w = entries[v.byWorst].analysis, &m = entries[v.byMedian].analysis;
    std::ostringstream t;
    t << "For " << withSeparators(budget) << " texels, " << entryLabel(w.spec) << " ("
      << w.spec.width << "x" << w.spec.height << ") keeps the most resolution everywhere: its "
      << "coarsest texel is " << fmt("%.4g", w.resolutionDeg.worst) << " deg, "
      << fmt("%.2f", w.resolutionDeg.worstOverIdeal) << " x the equal-area ideal";
    if (v.byMedian == v.byWorst)
        t << "; it has the finest median texel too (" << fmt("%.4g", m.resolutionDeg.median)
          << " deg).";
    else
        t << "; " << entryLabel(m.spec) << " (" << m.spec.width << "x" << m.spec.height
          << ") has the finest median texel (" << fmt("%.4g", m.resolutionDeg.median)
          << " deg), at the cost of a coarsest texel of " << fmt("%.4g", m.resolutionDeg.worst)
          << " deg.";
    v.text = t.str();
    return v;
}

}  // namespace

int sizeForTexelBudget(LayoutKind kind, long long budget, CubeArrangement a) {
    const LayoutSpec probe = LayoutSpec::withSize(kind, 64, Convention::GL, a);
    const double perSize2 = double(probe.width) * probe.height / (64.0 * 64.0);
    int n = std::max(1, static_cast<int>(std::lround(std::sqrt(budget / perSize2))));
    for (int d = 0; d < 64; ++d)  // the nearest size the layout accepts
        for (int m : {n - d, n + d}) {
            if (m < 2) continue;
            try {
                makeLayout(LayoutSpec::withSize(kind, m, Convention::GL, a));
                return m;
            } catch (const Error&) {
            }
        }
    throw Error(ErrorKind::Usage, std::string("no size of ") + layoutName(kind) + " fits");
}

std::vector<LayoutSpec> reportLayouts(const ReportOptions& o) {
    if (o.texelBudget < 16)
        throw Error(ErrorKind::Usage, "a report's texel budget must be at least 16, got " +
                                          std::to_string(o.texelBudget));
    // Each layout once, in the order given (a name and its alias are one layout).
    std::vector<LayoutKind> kinds;
    for (LayoutKind k : o.layouts.empty() ? allLayoutKinds() : o.layouts)
        if (std::find(kinds.begin(), kinds.end(), k) == kinds.end()) kinds.push_back(k);
    const std::vector<CubeArrangement> arrangements =
        o.arrangements.empty()
            ? std::vector<CubeArrangement>{CubeArrangement::Grid3x2, CubeArrangement::HCross}
            : o.arrangements;
    std::vector<LayoutSpec> v;
    std::vector<CubeArrangement> seen;
    for (LayoutKind k : kinds) {
        if (k != LayoutKind::Cube) {
            v.push_back(LayoutSpec::withSize(k, sizeForTexelBudget(k, o.texelBudget)));
            continue;
        }
        for (CubeArrangement a : arrangements) {
            if (std::find(seen.begin(), seen.end(), a) != seen.end()) continue;
            seen.push_back(a);
            // The openexr preset's own arrangement: the gl preset has no exr cube.
            const Convention c =
                a == CubeArrangement::OpenEXR ? Convention::OpenEXR : Convention::GL;
            v.push_back(LayoutSpec::withSize(k, sizeForTexelBudget(k, o.texelBudget, a), c, a));
        }
    }
    return v;
}

std::vector<std::string> reportFileNames(const ReportOptions& o) {
    std::vector<std::string> names;
    for (const LayoutSpec& s : reportLayouts(o))
        for (const Shown& sh : kShown) names.push_back(pictureName(s, sh));
    names.push_back(kCdfName);
    names.push_back("index.html");
    return names;
}

Report makeReport(const ReportOptions& o) {
    const std::vector<LayoutSpec> specs = reportLayouts(o);
    Report report;
    std::vector<ReportEntry>& entries = report.entries;
    std::vector<std::pair<std::string, std::vector<double>>> cdf;
    std::vector<std::unique_ptr<Layout>> layouts;
    for (const LayoutSpec& spec : specs) {
        layouts.push_back(makeLayout(spec));
        ReportEntry e;
        e.analysis = analyzeLayout(*layouts.back(), o.threads);
        entries.push_back(std::move(e));
        // The analyses are most of the work; the pictures follow on the shared scales.
        if (o.progress) o.progress(0.5 * entries.size() / specs.size());
    }
    // One colour scale per quantity over every entry, so that the pictures compare by eye.
    double saLo = 1e30, saHi = 0, anHi = 1;
    for (const ReportEntry& e : entries) {
        saLo = std::min(saLo, e.analysis.solidAngle.min);
        saHi = std::max(saHi, e.analysis.solidAngle.max);
        anHi = std::max(anHi, e.analysis.anisotropy.max);
    }
    for (size_t k = 0; k < entries.size(); ++k) {
        const Layout& L = *layouts[k];
        const std::string label = entryLabel(specs[k]);
        for (const Shown& sh : kShown) {
            const std::string name = pictureName(specs[k], sh);
            const Image values = sh.sphere ? quantityOnSphere(L, sh.q, 640, o.threads)
                                           : quantityImage(L, sh.q, o.threads);
            const bool sa = sh.q == Quantity::SolidAngle;
            // The layout's own solid-angle image is the CDF's too.
            if (sa && !sh.sphere) cdf.emplace_back(label, normalizedSolidAngles(values));
            report.files.push_back(
                picture(name, values, label + (sh.sphere ? " on the sphere" : "") + ": " + sh.title,
                        sa ? saLo : 1.0, sa ? saHi : anHi));
            entries[k].pictures.push_back(name);
        }
        if (o.progress) o.progress(0.5 + 0.5 * (k + 1) / entries.size());
    }
    report.files.push_back({kCdfName, Image(), cdfSvg(cdf)});
    report.verdict = decide(entries, o.texelBudget);

    std::ostringstream h;
    h << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n"
      << "<title>envmap layout analysis</title>\n<style>body{font-family:sans-serif;margin:2em;"
      << "background:#fafafa}table{border-collapse:collapse}td,th{border:1px solid #ccc;"
      << "padding:4px 8px;text-align:right}th{background:#eee}td:first-child{text-align:left}"
      << "tr.best td{background:#e6f4e6}#verdict{font-size:1.15em;border-left:4px solid #2ca02c;"
      << "padding:0.5em 1em;background:#fff}.grid{display:grid;grid-template-columns:"
      << "repeat(auto-fill,minmax(300px,1fr));gap:12px}figure{margin:0;background:#fff;"
      << "padding:6px;border:1px solid #ddd}figcaption{font-size:0.9em;text-align:center}"
      << "img{max-width:100%}</style></head><body>\n"
      << "<h1>Which layout keeps the most resolution for " << withSeparators(o.texelBudget)
      << " texels?</h1>\n<p id=\"verdict\">" << htmlEscape(report.verdict.text) << "</p>\n"
      << "<p>Each layout at the size whose image holds about " << withSeparators(o.texelBudget)
      << " texels. Statistics over the texels wholly inside each layout's valid region, from "
      << "exact texel solid angles and analytic Jacobians (<code>envmap analyze</code>); "
      << "resolution is the square root of a texel's solid angle, and the worst (coarsest) "
      << "texel is the detail a map keeps everywhere. The recommended rows are green.</p>\n"
      << "<table id=\"analysis\"><tr><th>layout</th><th>image</th><th>texels</th>"
      << "<th>used fraction</th><th>solid angle max/min</th><th>resolution best (deg)</th>"
      << "<th>median (deg)</th><th>worst (deg)</th><th>worst / equal-area ideal</th>"
      << "<th>anisotropy median</th><th>anisotropy max</th></tr>\n";
    for (size_t k = 0; k < entries.size(); ++k) {
        const LayoutAnalysis& a = entries[k].analysis;
        const bool best = k == report.verdict.byWorst || k == report.verdict.byMedian;
        h << (best ? "<tr class=\"best\">" : "<tr>") << "<td>" << entryLabel(a.spec) << "</td><td>"
          << a.spec.width << "x" << a.spec.height << "</td><td>" << a.texels << "</td><td>"
          << fmt("%.4f", a.usedFraction) << "</td><td>" << fmt("%.4f", a.solidAngle.maxOverMin)
          << "</td><td>" << fmt("%.5f", a.resolutionDeg.best) << "</td><td>"
          << fmt("%.5f", a.resolutionDeg.median) << "</td><td>"
          << fmt("%.5f", a.resolutionDeg.worst) << "</td><td>"
          << fmt("%.4f", a.resolutionDeg.worstOverIdeal) << "</td><td>"
          << fmt("%.4f", a.anisotropy.median) << "</td><td>" << fmt("%.4f", a.anisotropy.max)
          << "</td></tr>\n";
    }
    h << "</table>\n<h2>Cumulative distribution of texel solid angle</h2>\n"
      << "<img src=\"" << kCdfName << "\" alt=\"solid angle CDF\">\n";
    for (size_t s = 0; s < std::size(kShown); ++s) {
        const Shown& sh = kShown[s];
        h << "<h2>" << (sh.q == Quantity::SolidAngle ? "Texel solid angle" : "Anisotropy")
          << (sh.sphere ? " on the sphere (a common lat-long grid)" : " in each layout's image")
          << ", one colour scale</h2>\n<div class=\"grid\">\n";
        for (size_t k = 0; k < entries.size(); ++k)
            h << "<figure><img src=\"" << entries[k].pictures[s] << "\" alt=\""
              << entries[k].pictures[s] << "\"><figcaption>"
              << htmlEscape(entries[k].analysis.spec.describe()) << "</figcaption></figure>\n";
        h << "</div>\n";
    }
    h << "</body></html>\n";
    report.files.push_back({"index.html", Image(), h.str()});
    return report;
}

}  // namespace envmap
