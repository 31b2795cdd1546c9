#include <envmap/flux.h>
#include <envmap/parallel.h>

#include <cmath>

namespace envmap {

std::vector<double> computeFlux(const Image& img, const Layout& layout, int threads,
                                size_t* nonFinite) {
    const int nc = img.channels;
    std::vector<double> rows(static_cast<size_t>(img.height) * nc, 0.0);
    std::vector<size_t> bad(img.height, 0);
    parallelFor(img.height, threads, [&](int j) {
        std::vector<double> om(img.width);
        layout.rowSolidAngles(j, om.data());
        double* r = &rows[static_cast<size_t>(j) * nc];
        for (int i = 0; i < img.width; ++i) {
            const float* p = img.at(i, j);
            for (int c = 0; c < nc; ++c) {
                if (!std::isfinite(p[c])) {
                    ++bad[j];
                    continue;
                }
                r[c] += om[i] * p[c];
            }
        }
    });
    std::vector<double> flux(nc, 0.0);
    size_t nbad = 0;
    for (int j = 0; j < img.height; ++j) {
        for (int c = 0; c < nc; ++c) flux[c] += rows[static_cast<size_t>(j) * nc + c];
        nbad += bad[j];
    }
    if (nonFinite) *nonFinite = nbad;
    return flux;
}

double relativeFluxDifference(const std::vector<double>& in, const std::vector<double>& out) {
    double worst = 0;
    for (size_t c = 0; c < in.size() && c < out.size(); ++c) {
        if (std::abs(in[c]) < 1e-30) continue;
        worst = std::max(worst, std::abs(out[c] - in[c]) / std::abs(in[c]));
    }
    return worst;
}

}  // namespace envmap
