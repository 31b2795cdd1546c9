// How far a prefiltered chain is from the GGX average it estimates, per level, on a real
// map: every level's texels (a sample of them on the large levels) against a brute-force sum
// over every source texel, L_t Omega_t D(h_t) (n.l_t)+ / sum of Omega_t D(h_t) (n.l_t)+ with
// h_t = normalize(n + l_t) (prefilter.h's definition), and the time of the chain.
//
//   prefilter_accuracy MAP [SIZE [SAMPLES]]    (a lat-long map; SIZE: level 0's face, 256)
#include <envmap/core/prefilter.h>
#include <envmap/io/image_io.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>

using namespace envmap;

int main(int argc, char** argv) {
    if (argc < 2) {
        std::fprintf(stderr, "usage: prefilter_accuracy MAP [SIZE [SAMPLES]]\n");
        return 2;
    }
    const Image src = readImage(argv[1]);
    const int size = argc > 2 ? std::atoi(argv[2]) : 256;
    PrefilterOptions o;
    if (argc > 3) o.samples = std::atoi(argv[3]);
    auto from = makeLayout(LayoutSpec::withSize(LayoutKind::LatLong, src.height));
    const LayoutSpec level0 =
        LayoutSpec::withSize(LayoutKind::Cube, size, Convention::GL, CubeArrangement::HStrip);
    const auto t0 = std::chrono::steady_clock::now();
    const std::vector<Image> chain = prefilterGGX(src, *from, level0, o);
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const std::vector<LayoutSpec> specs = prefilterLevels(level0, 0);
    std::printf("%s, %d-px chain, %d samples: %.3f s\n", argv[1], size, o.samples, seconds);
    std::printf("level  roughness  texels checked  relative RMSE  worst texel\n");
    std::vector<double> om(src.width);
    for (size_t k = 1; k < chain.size(); ++k) {
        const double r = roughnessOfLevel(static_cast<int>(k), static_cast<int>(chain.size()));
        const double alpha = r * r;
        auto L = makeLayout(specs[k]);
        const int texels = chain[k].width * chain[k].height;
        const int stride = std::max(1, texels / 400);
        double se = 0, ss = 0, worst = 0;
        int checked = 0;
        for (int t = 0; t < texels; t += stride) {
            const int i = t % chain[k].width, j = t / chain[k].width;
            Vec3 n;
            if (!L->direction({i + 0.5, j + 0.5}, &n)) continue;
            double acc[3] = {0, 0, 0}, wsum = 0;
            for (int y = 0; y < src.height; ++y) {
                from->rowSolidAngles(y, om.data());
                for (int x = 0; x < src.width; ++x) {
                    Vec3 l;
                    from->direction({x + 0.5, y + 0.5}, &l);
                    const double nl = dot(n, l);
                    if (nl <= 0) continue;
                    const double w = om[x] * nl * ggxDistribution(dot(n, normalize(n + l)), alpha);
                    for (int c = 0; c < 3; ++c) acc[c] += w * src.at(x, y)[c];
                    wsum += w;
                }
            }
            for (int c = 0; c < 3; ++c) {
                const double ref = acc[c] / wsum, e = chain[k].at(i, j)[c] - ref;
                se += e * e, ss += ref * ref;
                worst = std::max(worst, std::abs(e) / ref);
            }
            ++checked;
        }
        std::printf("%5zu  %9.3f  %14d  %12.3f%%  %10.2f%%\n", k, r, checked,
                    100 * std::sqrt(se / ss), 100 * worst);
    }
    return 0;
}
