#include <envmap/core/bright_texels.h>
#include <envmap/core/parallel.h>

#include <algorithm>
#include <cmath>

namespace envmap {

std::vector<BrightTexel> splitBrightTexels(Image& src, const Layout& L, int threads) {
    std::vector<BrightTexel> bright;
    const int nc = src.channels;
    const auto brightness = [&](int i, int j) {
        double v = 0;
        for (int c = 0; c < std::min(nc, 3); ++c) v = std::max(v, double(src.at(i, j)[c]));
        return v;
    };
    std::vector<double> rowFlux(src.height, 0.0);
    parallelFor(src.height, threads, [&](int j) {
        std::vector<double> om(src.width);
        L.rowSolidAngles(j, om.data());
        double f = 0;
        for (int i = 0; i < src.width; ++i) {
            const double v = brightness(i, j);
            if (om[i] > 0 && std::isfinite(v)) f += v * om[i];
        }
        rowFlux[j] = f;
    });
    double flux = 0;
    for (double f : rowFlux) flux += f;
    const double threshold = kBrightFactor * flux / (4 * kPi);
    struct Candidate {
        int i, j;
        double flux;
    };
    std::vector<std::vector<Candidate>> rows(src.height);
    if (threshold > 0)
        parallelFor(src.height, threads, [&](int j) {
            std::vector<double> om;
            for (int i = 0; i < src.width; ++i) {
                const double v = brightness(i, j);
                if (!(v > threshold) || !std::isfinite(v)) continue;
                if (om.empty()) {
                    om.resize(src.width);
                    L.rowSolidAngles(j, om.data());
                }
                if (om[i] > 0) rows[j].push_back({i, j, v * om[i]});
            }
        });
    std::vector<Candidate> chosen;
    for (const auto& r : rows) chosen.insert(chosen.end(), r.begin(), r.end());
    std::sort(chosen.begin(), chosen.end(), [](const Candidate& a, const Candidate& b) {
        return a.flux != b.flux ? a.flux > b.flux : (a.j != b.j ? a.j < b.j : a.i < b.i);
    });
    if (chosen.size() > kMaxBrightTexels) chosen.resize(kMaxBrightTexels);
    for (const Candidate& c : chosen) {
        BrightTexel b;
        L.direction({c.i + 0.5, c.j + 0.5}, &b.d);
        b.omega = L.texelSolidAngle(c.i, c.j);
        b.L.assign(src.at(c.i, c.j), src.at(c.i, c.j) + nc);
        for (int k = 0; k < nc; ++k) src.at(c.i, c.j)[k] = 0;
        bright.push_back(std::move(b));
    }
    return bright;
}

}  // namespace envmap
