#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>
#include <envmap/analysis/heatmap.h>
#include <envmap/core/error.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace envmap {
namespace {

constexpr const char* kFont = "DejaVuSans";
constexpr float kNoData[3] = {0.18f, 0.18f, 0.18f};

// Mean of the non-zero finite values of each f x f block.
Image boxReduce(const Image& v, int f) {
    Image out((v.width + f - 1) / f, (v.height + f - 1) / f, 1, {"Y"});
    for (int J = 0; J < out.height; ++J)
        for (int I = 0; I < out.width; ++I) {
            double s = 0;
            int n = 0;
            for (int j = J * f; j < std::min(v.height, (J + 1) * f); ++j)
                for (int i = I * f; i < std::min(v.width, (I + 1) * f); ++i) {
                    const float x = *v.at(i, j);
                    if (x != 0 && std::isfinite(x)) s += x, ++n;
                }
            *out.at(I, J) = n ? static_cast<float>(s / n) : 0.0f;
        }
    return out;
}

std::string label(double v) {
    char buf[32];
    const double a = std::abs(v);
    if (a != 0 && (a < 1e-2 || a >= 1e4))
        std::snprintf(buf, sizeof buf, "%.3e", v);
    else
        std::snprintf(buf, sizeof buf, "%.4g", v);
    return buf;
}

void text(OIIO::ImageBuf& buf, int x, int y, const std::string& s, int size) {
    const float white[3] = {0.92f, 0.92f, 0.92f};
    if (!OIIO::ImageBufAlgo::render_text(buf, x, y, s, size, kFont, white))
        throw Error(ErrorKind::Output,
                    "cannot draw heatmap labels: OpenImageIO found no DejaVuSans font "
                    "(Debian package fonts-dejavu-core)");
}

}  // namespace

void heatColour(double t, float* rgb) {
    // matplotlib viridis at t = 0, 1/9, ..., 1 (sRGB).
    static const float ramp[10][3] = {{0.267f, 0.005f, 0.329f}, {0.283f, 0.131f, 0.449f},
                                      {0.262f, 0.242f, 0.521f}, {0.220f, 0.343f, 0.549f},
                                      {0.177f, 0.438f, 0.558f}, {0.143f, 0.523f, 0.556f},
                                      {0.120f, 0.607f, 0.540f}, {0.166f, 0.691f, 0.497f},
                                      {0.320f, 0.771f, 0.411f}, {0.993f, 0.906f, 0.144f}};
    t = std::clamp(std::isfinite(t) ? t : 0.0, 0.0, 1.0) * 9;
    const int k = std::min(8, static_cast<int>(t));
    const float f = static_cast<float>(t - k);
    for (int c = 0; c < 3; ++c) rgb[c] = ramp[k][c] + f * (ramp[k + 1][c] - ramp[k][c]);
}

Image renderHeatmap(const Image& values, const HeatmapOptions& o) {
    if (values.channels != 1) throw Error(ErrorKind::Usage, "heatmap: one channel expected");
    const int f = std::max(1, (std::max(values.width, values.height) + o.maxSide - 1) / o.maxSide);
    const Image v = f > 1 ? boxReduce(values, f) : values;

    double lo = o.lo, hi = o.hi;
    if (lo == 0 && hi == 0) {
        lo = HUGE_VAL, hi = -HUGE_VAL;
        for (float x : v.pixels)
            if (x != 0 && std::isfinite(x))
                lo = std::min<double>(lo, x), hi = std::max<double>(hi, x);
        if (!(lo <= hi)) lo = 0, hi = 1;
    }
    const bool logScale = o.allowLog && lo > 0 && hi / lo > 20;
    auto norm = [&](double x) {
        if (hi <= lo) return 0.5;
        return logScale ? std::log(x / lo) / std::log(hi / lo) : (x - lo) / (hi - lo);
    };

    std::string title = o.title;
    if (logScale) title += " (log scale)";
    if (f > 1) title += "  [" + std::to_string(f) + "x" + std::to_string(f) + " texel means]";
    const OIIO::ROI titleBox = OIIO::ImageBufAlgo::text_size(title, 16, kFont);
    const int titleW = titleBox.defined() ? titleBox.width() : 0;

    // Map on the left, a 28-pixel bar and its labels on the right, the title on top.
    const int margin = 12, top = 40, barW = 28, labelW = 110;
    const int mapH = std::max(v.height, 160);
    const int W = std::max(margin + v.width + margin + barW + 8 + labelW, 2 * margin + titleW);
    const int H = top + mapH + margin;
    Image img(W, H, 3, {"R", "G", "B"});
    for (size_t t = 0; t < img.pixels.size(); ++t) img.pixels[t] = 0.08f;
    for (int j = 0; j < v.height; ++j)
        for (int i = 0; i < v.width; ++i) {
            const float x = *v.at(i, j);
            float* p = img.at(margin + i, top + j);
            if (x != 0 && std::isfinite(x))
                heatColour(norm(x), p);
            else
                std::copy(kNoData, kNoData + 3, p);
        }
    const int bx = margin + v.width + margin, by = top, bh = mapH;
    for (int j = 0; j < bh; ++j) {
        float rgb[3];
        heatColour(1.0 - (j + 0.5) / bh, rgb);
        for (int i = 0; i < barW; ++i) std::copy(rgb, rgb + 3, img.at(bx + i, by + j));
    }

    OIIO::ImageBuf buf(OIIO::ImageSpec(W, H, 3, OIIO::TypeDesc::FLOAT), img.pixels.data());
    text(buf, margin, 26, title, 16);
    const int ticks = 5;
    for (int k = 0; k < ticks; ++k) {
        const double t = double(k) / (ticks - 1);
        const double value = logScale ? lo * std::pow(hi / lo, t) : lo + t * (hi - lo);
        const int y = by + static_cast<int>((1 - t) * (bh - 1));
        for (int i = 0; i < 6; ++i) {
            float* p = img.at(bx + barW + i, std::clamp(y, 0, H - 1));
            p[0] = p[1] = p[2] = 0.92f;
        }
        text(buf, bx + barW + 8, std::clamp(y + 5, 14, H - 4), label(value), 13);
    }
    img.metadata["oiio:ColorSpace"] = "sRGB";
    return img;
}

}  // namespace envmap
