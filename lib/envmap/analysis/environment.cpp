#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>
#include <envmap/analysis/environment.h>
#include <envmap/core/error.h>
#include <envmap/core/parallel.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>

namespace envmap {

double DiscLight::solidAngle() const {
    return 2 * kPi * (1 - std::cos(radius));
}

namespace {

// Orthonormal basis around n (Duff et al. 2017, "Building an Orthonormal Basis, Revisited").
void basis(Vec3 n, Vec3* t, Vec3* b) {
    const double s = std::copysign(1.0, n.z);
    const double a = -1.0 / (s + n.z), c = n.x * n.y * a;
    *t = {1 + s * n.x * n.x * a, s * c, -s * n.x};
    *b = {c, s + n.y * n.y * a, -n.y};
}

// A text label as a coverage mask (1 on the glyphs), drawn by OpenImageIO in DejaVu Sans.
struct Label {
    int w = 0, h = 0;
    std::vector<float> mask;
    // Bilinear coverage at (u, v) in [0, 1]^2, v down; 0 outside.
    double at(double u, double v) const {
        const double x = u * w - 0.5, y = v * h - 0.5;
        if (!(x >= 0 && y >= 0 && x < w - 1 && y < h - 1)) return 0;
        const int i = int(x), j = int(y);
        const double fx = x - i, fy = y - j;
        const float* r0 = &mask[size_t(j) * w + i];
        const float* r1 = r0 + w;
        return (1 - fy) * ((1 - fx) * r0[0] + fx * r0[1]) + fy * ((1 - fx) * r1[0] + fx * r1[1]);
    }
};

Label drawLabel(const std::string& text) {
    Label L;
    L.w = 96, L.h = 64;
    OIIO::ImageBuf buf(OIIO::ImageSpec(L.w, L.h, 1, OIIO::TypeDesc::FLOAT));
    const float white[1] = {1.0f};
    if (!OIIO::ImageBufAlgo::render_text(buf, L.w / 2, L.h / 2, text, 52, "DejaVuSans-Bold", white,
                                         OIIO::ImageBufAlgo::TextAlignX::Center,
                                         OIIO::ImageBufAlgo::TextAlignY::Center))
        throw Error(ErrorKind::Usage,
                    "cannot draw the grid's axis labels: OpenImageIO found no DejaVuSans-Bold "
                    "font (Debian package fonts-dejavu-core)");
    L.mask.resize(size_t(L.w) * L.h);
    buf.get_pixels(OIIO::ROI(0, L.w, 0, L.h, 0, 1, 0, 1), OIIO::TypeDesc::FLOAT, L.mask.data());
    return L;
}

}  // namespace

Image rasterize(const Environment& env, const Layout& layout, int s, int threads) {
    const int nc = env.channels;
    Image img(layout.width(), layout.height(), nc);
    parallelFor(img.height, threads, [&](int j) {
        std::vector<float> v(nc);
        std::vector<double> acc(nc);
        std::vector<double> omega(img.width);
        layout.rowSolidAngles(j, omega.data());
        for (int i = 0; i < img.width; ++i) {
            // Rim texels that overlap the valid region only by a sliver get a finer grid.
            for (int ss : {s, 4 * s}) {
                std::fill(acc.begin(), acc.end(), 0.0);
                double wsum = 0;
                for (int b = 0; b < ss; ++b)
                    for (int a = 0; a < ss; ++a) {
                        const Vec2 p{i + (a + 0.5) / ss, j + (b + 0.5) / ss};
                        Vec3 d;
                        if (!layout.direction(p, &d)) continue;
                        const double w = layout.areaElement(p);
                        if (!(w > 0)) continue;
                        env.smooth(d, v.data());
                        for (int c = 0; c < nc; ++c) acc[c] += w * v[c];
                        wsum += w;
                    }
                float* o = img.at(i, j);
                if (wsum > 0) {
                    for (int c = 0; c < nc; ++c) o[c] = static_cast<float>(acc[c] / wsum);
                    break;
                }
                if (!(omega[i] > 0)) break;
                if (ss > s) {  // a sliver no sample hit: its nearest valid point
                    Vec3 d;
                    if (layout.direction(layout.nearestValid({i + 0.5, j + 0.5}), &d)) {
                        env.smooth(d, v.data());
                        for (int c = 0; c < nc; ++c) o[c] = v[c];
                    }
                }
            }
        }
    });
    // Disc lights: stratified points uniform in solid angle over each cap (a Fibonacci
    // spiral in (cos theta, phi)); each carries an equal share of the disc's flux.
    // The shares are summed per texel in double and added to the float texel once: adding
    // 8192 small shares to a float one by one loses ~1e-4 of the flux.
    for (const DiscLight& L : env.discs) {
        Vec3 t, b;
        basis(L.dir, &t, &b);
        const int count = 8192;
        const double cosR = std::cos(L.radius), share = L.solidAngle() / count;
        const double golden = kPi * (3.0 - std::sqrt(5.0));
        std::map<std::pair<int, int>, double> weight;  // texel -> sum of share / Omega
        for (int k = 0; k < count; ++k) {
            const double ct = 1.0 - (1.0 - cosR) * (k + 0.5) / count;
            const double st = std::sqrt(std::max(0.0, 1.0 - ct * ct)), ph = golden * k;
            const Vec3 d = normalize(ct * L.dir + st * std::cos(ph) * t + st * std::sin(ph) * b);
            const Vec2 p = layout.position(d);
            const int i = std::clamp(static_cast<int>(p.x), 0, img.width - 1);
            const int j = std::clamp(static_cast<int>(p.y), 0, img.height - 1);
            const double om = layout.texelSolidAngle(i, j);
            if (!(om > 0)) continue;
            weight[{i, j}] += share / om;
        }
        for (const auto& [ij, w] : weight) {
            float* o = img.at(ij.first, ij.second);
            for (int c = 0; c < nc && c < 3; ++c)
                o[c] = static_cast<float>(o[c] + L.radiance[c] * w);
        }
    }
    return img;
}

std::vector<double> environmentFlux(const Environment& env, int n) {
    // Equal-area octahedral quadrature: every cell has solid angle 4 pi / n^2.
    auto L = makeLayout(LayoutSpec::withSize(LayoutKind::EqualAreaOctahedral, n));
    Environment smoothOnly = env;
    smoothOnly.discs.clear();
    Image img = rasterize(smoothOnly, *L, 2);
    std::vector<double> flux(env.channels, 0.0);
    const double om = 4 * kPi / (static_cast<double>(n) * n);
    for (int j = 0; j < n; ++j) {
        std::vector<double> row(env.channels, 0.0);
        for (int i = 0; i < n; ++i)
            for (int c = 0; c < env.channels; ++c) row[c] += img.at(i, j)[c];
        for (int c = 0; c < env.channels; ++c) flux[c] += row[c] * om;
    }
    for (const DiscLight& d : env.discs)
        for (int c = 0; c < env.channels && c < 3; ++c) flux[c] += d.radiance[c] * d.solidAngle();
    return flux;
}

Environment proceduralSky(const SkyParams& p) {
    Environment env;
    env.channels = 3;
    const Vec3 sun = normalize(p.sunDirection);
    DiscLight disc{
        sun,
        p.sunRadiusDeg * kPi / 180.0,
        {float(p.sunRadiance), float(p.sunRadiance * 0.93), float(p.sunRadiance * 0.82)}};
    // Ground radiance: Lambertian albedo times the irradiance of a horizontal plane from
    // the sun (L * Omega * cos) and the sky (about pi times its mean radiance), over pi.
    const double skyMean = 0.5 * (p.skyZenith + p.skyHorizon);
    const double sunIrr = p.sunRadiance * disc.solidAngle() * std::max(0.0, sun.y);
    const double ground = p.groundAlbedo * (sunIrr + kPi * skyMean) / kPi;
    const bool grid = p.orientationGrid;
    // Coloured caps on the axes (+X red, +Y green, +Z blue; the negative axes dimmer), each
    // labelled, upright for a camera that turned or tilted to it from the view along -Z.
    struct AxisMark {
        Vec3 axis, up, right;
        Label label;
    };
    auto marks = std::make_shared<std::vector<AxisMark>>();
    if (grid) {
        const Vec3 axes[6] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
        const Vec3 ups[6] = {{0, 1, 0}, {0, 1, 0}, {0, 0, 1}, {0, 0, -1}, {0, 1, 0}, {0, 1, 0}};
        const char* names[6] = {"+X", "-X", "+Y", "-Y", "+Z", "-Z"};
        for (int k = 0; k < 6; ++k)
            marks->push_back({axes[k], ups[k], cross(axes[k], ups[k]), drawLabel(names[k])});
    }
    env.smooth = [=](Vec3 d, float* out) {
        double r, g, b;
        if (d.y >= 0) {
            const double h = std::pow(1.0 - d.y, 3.0);  // 1 at the horizon, 0 at zenith
            const double base = p.skyZenith + (p.skyHorizon - p.skyZenith) * h;
            const double mu = dot(d, sun);
            const double aureole = 0.08 * (1 - 0.81) / std::pow(1 + 0.81 - 1.8 * mu, 1.5);
            r = base * (0.45 + 0.55 * h) + aureole;
            g = base * (0.65 + 0.35 * h) + aureole * 0.95;
            b = base * 1.0 + aureole * 0.85;
        } else {
            const double fade = std::exp(8.0 * d.y);  // a soft horizon line
            r = ground * 0.95 * (1 - fade) + p.skyHorizon * 0.7 * fade;
            g = ground * 0.85 * (1 - fade) + p.skyHorizon * 0.8 * fade;
            b = ground * 0.7 * (1 - fade) + p.skyHorizon * 0.9 * fade;
        }
        if (grid) {
            // 15-degree lines of longitude and latitude, and the labelled axis caps, to make
            // flips and seams obvious.
            const double lon = std::atan2(d.x, d.z) * 180 / kPi,
                         lat = std::asin(std::clamp(d.y, -1.0, 1.0)) * 180 / kPi;
            auto nearLine = [](double a) {
                return std::abs(a / 15.0 - std::round(a / 15.0)) < 0.04;
            };
            if (nearLine(lon) || nearLine(lat)) r *= 0.3, g *= 0.3, b *= 0.3;
            for (int k = 0; k < 6; ++k) {
                const AxisMark& m = (*marks)[k];
                const double c = dot(d, m.axis);
                if (c < std::cos(9 * kPi / 180)) continue;
                const double s = (k % 2 == 0) ? 4.0 : 1.5;
                r = (k / 2 == 0) * s, g = (k / 2 == 1) * s, b = (k / 2 == 2) * s;
                // The label on the gnomonic plane tangent at the axis, as a camera at the
                // centre looking along the axis sees it (right = axis x up, see camera.h).
                const double u = dot(d, m.right) / c, v = dot(d, m.up) / c;
                const double half = std::tan(7.5 * kPi / 180);
                const double ink = m.label.at(0.5 + 0.5 * u / half, 0.5 - 0.5 * v / (half * 2 / 3));
                const double keep = 1 - 0.9 * ink;
                r *= keep, g *= keep, b *= keep;
            }
        }
        out[0] = float(r), out[1] = float(g), out[2] = float(b);
    };
    env.discs.push_back(disc);
    return env;
}

Vec3 sunDirectionFrom(double elevationDeg, double azimuthDeg) {
    const double e = elevationDeg * kPi / 180, a = azimuthDeg * kPi / 180;
    return {std::cos(e) * std::sin(a), std::sin(e), std::cos(e) * std::cos(a)};
}

}  // namespace envmap
