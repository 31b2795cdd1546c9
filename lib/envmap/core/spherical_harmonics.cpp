#include <envmap/core/error.h>
#include <envmap/core/parallel.h>
#include <envmap/core/spherical_harmonics.h>

#include <cmath>
#include <mutex>

namespace envmap {

void shBasis(Vec3 d, int order, double* y) {
    const double x = d.x, yy = d.y, z = d.z;
    // Normalisation constants sqrt((2l+1)/(4 pi) (l-|m|)!/(l+|m|)!) times the polynomials'
    // factors, multiplied out (Sloan 2008, appendix A1), without the Condon-Shortley sign.
    y[0] = 0.28209479177387814;  // 1 / (2 sqrt(pi))
    if (order < 2) return;
    y[1] = 0.4886025119029199 * yy;  // sqrt(3 / (4 pi))
    y[2] = 0.4886025119029199 * z;
    y[3] = 0.4886025119029199 * x;
    if (order < 3) return;
    y[4] = 1.0925484305920792 * x * yy;  // sqrt(15 / (4 pi))
    y[5] = 1.0925484305920792 * yy * z;
    y[6] = 0.31539156525252005 * (3 * z * z - 1);  // sqrt(5 / (16 pi))
    y[7] = 1.0925484305920792 * x * z;
    y[8] = 0.5462742152960396 * (x * x - yy * yy);  // sqrt(15 / (16 pi))
    if (order < 4) return;
    y[9] = 0.5900435899266435 * yy * (3 * x * x - yy * yy);  // sqrt(35 / (32 pi))
    y[10] = 2.890611442640554 * x * yy * z;                  // sqrt(105 / (4 pi))
    y[11] = 0.4570457994644658 * yy * (5 * z * z - 1);       // sqrt(21 / (32 pi))
    y[12] = 0.3731763325901154 * z * (5 * z * z - 3);        // sqrt(7 / (16 pi))
    y[13] = 0.4570457994644658 * x * (5 * z * z - 1);
    y[14] = 1.445305721320277 * z * (x * x - yy * yy);  // sqrt(105 / (16 pi))
    y[15] = 0.5900435899266435 * x * (x * x - 3 * yy * yy);
    if (order < 5) return;
    const double x2 = x * x, y2 = yy * yy, z2 = z * z;
    y[16] = 2.5033429417967046 * x * yy * (x2 - y2);             // 3/4 sqrt(35 / pi)
    y[17] = 1.7701307697799304 * yy * z * (3 * x2 - y2);         // 3/4 sqrt(35 / (2 pi))
    y[18] = 0.9461746957575601 * x * yy * (7 * z2 - 1);          // 3/4 sqrt(5 / pi)
    y[19] = 0.6690465435572892 * yy * z * (7 * z2 - 3);          // 3/4 sqrt(5 / (2 pi))
    y[20] = 0.10578554691520431 * (35 * z2 * z2 - 30 * z2 + 3);  // 3/16 sqrt(1 / pi)
    y[21] = 0.6690465435572892 * x * z * (7 * z2 - 3);
    y[22] = 0.47308734787878004 * (x2 - y2) * (7 * z2 - 1);  // 3/8 sqrt(5 / pi)
    y[23] = 1.7701307697799304 * x * z * (x2 - 3 * y2);
    y[24] = 0.6258357354491761 * (x2 * (x2 - 3 * y2) - y2 * (3 * x2 - y2));  // 3/16 sqrt(35 / pi)
}

double shCosineLobe(int l) {
    if (l == 0) return kPi;
    if (l == 1) return 2 * kPi / 3;
    if (l % 2) return 0;
    // Ramamoorthi & Hanrahan 2001, eq. 9: A_l = 2 pi (-1)^(l/2 - 1) / ((l + 2)(l - 1))
    //   * l! / (2^l ((l/2)!)^2) for even l >= 2.
    double fact = 1;
    for (int k = 1; k <= l; ++k) fact *= k;
    double half = 1;
    for (int k = 1; k <= l / 2; ++k) half *= k;
    const double sign = (l / 2 - 1) % 2 ? -1 : 1;
    return 2 * kPi * sign / ((l + 2.0) * (l - 1.0)) * fact / (std::pow(2.0, l) * half * half);
}

ShCoefficients projectSH(const Image& img, const Layout& layout, int order, int threads,
                         const std::function<void(double)>& progress) {
    if (order < 1 || order > kMaxShOrder)
        throw Error(ErrorKind::Usage, "spherical-harmonic order must be 1 to " +
                                          std::to_string(kMaxShOrder) + " (got " +
                                          std::to_string(order) + ")");
    const int nc = img.channels, nk = order * order;
    std::vector<double> rows(static_cast<size_t>(img.height) * nc * nk, 0.0);
    std::mutex progressLock;
    int rowsDone = 0;
    parallelFor(img.height, threads, [&](int j) {
        std::vector<double> om(img.width);
        layout.rowSolidAngles(j, om.data());
        double* acc = &rows[static_cast<size_t>(j) * nc * nk];
        double y[kMaxShOrder * kMaxShOrder], ytexel[kMaxShOrder * kMaxShOrder];
        for (int i = 0; i < img.width; ++i) {
            if (!(om[i] > 0)) continue;
            // The texel's integral of Y: its solid angle shared among n x n points (2 x 2;
            // 4 x 4 where the texel is partly outside the valid region), each weighted by
            // the area element there, points outside weighing 0. A rim texel none of whose
            // points is inside is evaluated at the nearest valid point of its centre. (The
            // centre alone, the midpoint rule, is 1.5x faster and measured 4x less accurate
            // on the mirror ball: 4e-3 against 1e-3 on a constant's higher coefficients.)
            const int n = layout.texelPartial(i, j) ? 4 : 2;
            for (int k = 0; k < nk; ++k) ytexel[k] = 0;
            double wsum = 0;
            for (int b = 0; b < n; ++b)
                for (int a = 0; a < n; ++a) {
                    const Vec2 p{i + (a + 0.5) / n, j + (b + 0.5) / n};
                    Vec3 d;
                    if (!layout.direction(p, &d)) continue;
                    const double w = layout.areaElement(p);
                    if (!(w > 0) || !std::isfinite(w)) continue;
                    shBasis(d, order, y);
                    for (int k = 0; k < nk; ++k) ytexel[k] += w * y[k];
                    wsum += w;
                }
            if (!(wsum > 0)) {
                Vec3 d;
                if (!layout.direction(layout.nearestValid({i + 0.5, j + 0.5}), &d)) continue;
                shBasis(d, order, ytexel);
                wsum = 1;
            }
            if (!(wsum > 0)) continue;
            const float* px = img.at(i, j);
            for (int c = 0; c < nc; ++c) {
                if (!std::isfinite(px[c])) continue;
                const double lw = px[c] * om[i] / wsum;
                for (int k = 0; k < nk; ++k) acc[c * nk + k] += lw * ytexel[k];
            }
        }
        if (progress) {
            std::lock_guard<std::mutex> hold(progressLock);
            progress(double(++rowsDone) / img.height);
        }
    });
    ShCoefficients sh;
    sh.order = order;
    sh.coefficients.assign(nc, std::vector<double>(nk, 0.0));
    for (int j = 0; j < img.height; ++j)
        for (int c = 0; c < nc; ++c)
            for (int k = 0; k < nk; ++k)
                sh.coefficients[c][k] += rows[(static_cast<size_t>(j) * nc + c) * nk + k];
    return sh;
}

ShCoefficients irradianceSH(const ShCoefficients& radiance) {
    ShCoefficients e = radiance;
    for (auto& ch : e.coefficients)
        for (int l = 0; l < e.order; ++l)
            for (int m = -l; m <= l; ++m) ch[l * (l + 1) + m] *= shCosineLobe(l);
    return e;
}

void evaluateSH(const ShCoefficients& sh, Vec3 d, float* out) {
    double y[kMaxShOrder * kMaxShOrder];
    shBasis(d, sh.order, y);
    const int nk = sh.order * sh.order;
    for (size_t c = 0; c < sh.coefficients.size(); ++c) {
        double s = 0;
        for (int k = 0; k < nk; ++k) s += sh.coefficients[c][k] * y[k];
        out[c] = static_cast<float>(s);
    }
}

}  // namespace envmap
