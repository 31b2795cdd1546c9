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
        const float* row = img.at(0, j);
        // Two interleaved partial sums per channel (even and odd texels) keep the adds
        // independent; the order is fixed, so the result is the same on every run.
        if (nc == 3) {
            double s[2][3] = {};
            for (int i = 0; i < img.width; ++i) {
                const float* p = row + 3 * static_cast<size_t>(i);
                double* acc = s[i & 1];
                if (std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2])) {
                    acc[0] += om[i] * p[0];
                    acc[1] += om[i] * p[1];
                    acc[2] += om[i] * p[2];
                    continue;
                }
                for (int c = 0; c < 3; ++c) {
                    if (std::isfinite(p[c]))
                        acc[c] += om[i] * p[c];
                    else
                        ++bad[j];
                }
            }
            for (int c = 0; c < 3; ++c) r[c] = s[0][c] + s[1][c];
            return;
        }
        for (int i = 0; i < img.width; ++i) {
            const float* p = row + static_cast<size_t>(i) * nc;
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
