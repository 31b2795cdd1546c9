#include <envmap/core/bright_texels.h>
#include <envmap/core/error.h>
#include <envmap/core/irradiance_map.h>
#include <envmap/core/parallel.h>
#include <envmap/core/resample.h>

#include <algorithm>
#include <cmath>
#include <mutex>

namespace envmap {

Image irradianceMap(Image src, const Layout& from, const Layout& to,
                    const IrradianceMapOptions& o) {
    if (o.workFace < 1) throw Error(ErrorKind::Usage, "the work cube's size must be positive");
    const int nc = src.channels;
    for (float& v : src.pixels)
        if (!std::isfinite(v)) v = 0;
    const std::vector<BrightTexel> bright = splitBrightTexels(src, from, o.threads);

    // The rest, area-filtered into a cube no finer than the source.
    const int sourceFace = std::max(1, static_cast<int>(std::lround(2.0 / centreTexelAngle(from))));
    const int face = std::max(1, std::min(o.workFace, sourceFace));
    const auto work = makeLayout(
        LayoutSpec::withSize(LayoutKind::Cube, face, Convention::GL, CubeArrangement::HStrip));
    ResampleOptions ro;
    ro.threads = o.threads;
    const Image rest = resample(src, from, *work, ro).image;
    src = Image();

    // Every point source: direction and radiance times solid angle, the work cube's texels
    // then the bright texels.
    struct Point {
        Vec3 d;
        std::vector<double> flux;
    };
    std::vector<Point> points;
    points.reserve(static_cast<size_t>(rest.width) * rest.height + bright.size());
    std::vector<double> om(rest.width);
    for (int j = 0; j < rest.height; ++j) {
        work->rowSolidAngles(j, om.data());
        for (int i = 0; i < rest.width; ++i) {
            Point p;
            if (!(om[i] > 0) || !work->direction({i + 0.5, j + 0.5}, &p.d)) continue;
            p.flux.resize(nc);
            bool any = false;
            for (int c = 0; c < nc; ++c) any |= (p.flux[c] = rest.at(i, j)[c] * om[i]) != 0;
            if (any) points.push_back(std::move(p));
        }
    }
    for (const BrightTexel& b : bright) {
        Point p{b.d, std::vector<double>(nc)};
        for (int c = 0; c < nc; ++c) p.flux[c] = b.L[c] * b.omega;
        points.push_back(std::move(p));
    }
    // As flat arrays for the inner loop.
    const size_t n = points.size();
    std::vector<double> dx(n), dy(n), dz(n), flux(n * nc);
    for (size_t k = 0; k < n; ++k) {
        dx[k] = points[k].d.x, dy[k] = points[k].d.y, dz[k] = points[k].d.z;
        for (int c = 0; c < nc; ++c) flux[k * nc + c] = points[k].flux[c];
    }
    points.clear();

    Image out(to.width(), to.height(), nc, rest.channelNames);
    std::mutex progressLock;
    int rowsDone = 0;
    parallelFor(out.height, o.threads, [&](int j) {
        std::vector<double> e(nc);
        for (int i = 0; i < out.width; ++i) {
            Vec3 nrm;
            if (!to.direction({i + 0.5, j + 0.5}, &nrm)) continue;
            std::fill(e.begin(), e.end(), 0.0);
            for (size_t k = 0; k < n; ++k) {
                const double c = nrm.x * dx[k] + nrm.y * dy[k] + nrm.z * dz[k];
                if (c <= 0) continue;
                for (int ch = 0; ch < nc; ++ch) e[ch] += c * flux[k * nc + ch];
            }
            float* p = out.at(i, j);
            for (int ch = 0; ch < nc; ++ch) p[ch] = static_cast<float>(e[ch] / kPi);
        }
        if (o.progress) {
            std::lock_guard<std::mutex> hold(progressLock);
            o.progress(double(++rowsDone) / out.height);
        }
    });
    return out;
}

}  // namespace envmap
