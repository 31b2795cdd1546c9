#include <envmap/core/flux.h>
#include <envmap/core/parallel.h>

#include <cmath>

namespace envmap {

void rowFlux(const float* row, const double* om, int width, int nc, double* sum,
             size_t* nonFinite) {
    size_t bad = 0;
    // Local partial sums (two interleaved ones per channel for RGB, even and odd texels)
    // keep the adds independent and in registers; the order is fixed, so the result is the
    // same on every run.
    if (nc == 3) {
        double s[2][3] = {};
        for (int i = 0; i < width; ++i) {
            const float* p = row + 3 * static_cast<size_t>(i);
            const double w = om[i] > 0 ? om[i] : 0.0;
            double* acc = s[i & 1];
            if (std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2])) {
                acc[0] += w * p[0];
                acc[1] += w * p[1];
                acc[2] += w * p[2];
                continue;
            }
            for (int c = 0; c < 3; ++c) {
                if (std::isfinite(p[c]))
                    acc[c] += w * p[c];
                else
                    ++bad;
            }
        }
        for (int c = 0; c < 3; ++c) sum[c] += s[0][c] + s[1][c];
    } else {
        for (int c = 0; c < nc; ++c) {
            double acc = 0;
            for (int i = 0; i < width; ++i) {
                const float v = row[static_cast<size_t>(i) * nc + c];
                if (!std::isfinite(v)) {
                    ++bad;
                    continue;
                }
                if (om[i] > 0) acc += om[i] * v;
            }
            sum[c] += acc;
        }
    }
    if (nonFinite) *nonFinite += bad;
}

std::vector<double> computeFlux(const Image& img, const Layout& layout, int threads,
                                size_t* nonFinite) {
    const int nc = img.channels;
    std::vector<double> rows(static_cast<size_t>(img.height) * nc, 0.0);
    std::vector<size_t> bad(img.height, 0);
    parallelFor(img.height, threads, [&](int j) {
        std::vector<double> om(img.width);
        layout.rowSolidAngles(j, om.data());
        rowFlux(img.at(0, j), om.data(), img.width, nc, &rows[static_cast<size_t>(j) * nc],
                &bad[j]);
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
