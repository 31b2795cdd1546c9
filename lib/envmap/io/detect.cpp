#include <envmap/core/error.h>
#include <envmap/io/detect.h>

#include <cmath>
#include <vector>

namespace envmap {
namespace {

// Fraction of the texels outside the inscribed disc of the square [x0, x0+n) x [0, n)
// that are dark relative to the disc's mean brightness.
double darkOutsideFraction(const Image& img, int x0, int n) {
    const int nc = std::min(img.channels, 3);
    double inside = 0;
    long insideCount = 0;
    std::vector<float> outside;
    for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
            const double a = 2.0 * (i + 0.5) / n - 1.0, b = 2.0 * (j + 0.5) / n - 1.0;
            const double r2 = a * a + b * b;
            const float* p = img.at(x0 + i, j);
            float m = 0;
            for (int c = 0; c < nc; ++c) m = std::max(m, std::abs(p[c]));
            if (r2 < 0.9)
                inside += m, ++insideCount;
            else if (r2 > 1.1 && std::isfinite(m))
                outside.push_back(m);
        }
    if (outside.empty() || insideCount == 0) return 0;
    const double mean = inside / insideCount;
    const double thr = std::max(1e-3 * mean, 1e-6);
    long dark = 0;
    for (float v : outside) dark += v <= thr;
    return double(dark) / outside.size();
}

// Completes a cube spec's arrangement from the aspect ratio (unless given) and checks that
// the size fits the layout; throws Error(Input) naming the file otherwise.
void fitLayout(LayoutSpec& s, bool arrangementGiven, const std::string& path) {
    const int w = s.width, h = s.height;
    const std::string size = std::to_string(w) + "x" + std::to_string(h);
    if (s.kind == LayoutKind::Cube && !arrangementGiven) {
        if (w * 3 == h * 4)
            s.arrangement = CubeArrangement::HCross;
        else if (w * 4 == h * 3)
            s.arrangement = CubeArrangement::VCross;
        else if (w == 6 * h)
            s.arrangement = CubeArrangement::HStrip;
        else if (h == 6 * w)
            s.arrangement = s.convention == Convention::OpenEXR ? CubeArrangement::OpenEXR
                                                                : CubeArrangement::VStrip;
        else if (w * 2 == h * 3)
            s.arrangement = CubeArrangement::Grid3x2;
        else
            throw Error(ErrorKind::Input,
                        path + ": " + size + " is no cube arrangement (4:3, 3:4, 6:1, 1:6, 3:2)");
    }
    try {
        s.conventionFrame();
    } catch (const Error& e) {
        throw Error(ErrorKind::Usage, path + ": " + e.what());
    }
    try {
        makeLayout(s);
    } catch (const Error& e) {
        throw Error(ErrorKind::Input,
                    path + ": " + size + " does not fit " + layoutName(s.kind) + ": " + e.what());
    }
}

std::string sizeText(const Image& img) {
    return std::to_string(img.width) + "x" + std::to_string(img.height);
}

}  // namespace

Detection detectLayout(const Image& img, const std::string& path, const LayoutHints& hints) {
    Detection det;
    LayoutSpec& s = det.spec;
    s.width = img.width;
    s.height = img.height;
    auto meta = [&](const char* k) -> std::string {
        auto it = img.metadata.find(k);
        return it == img.metadata.end() ? std::string() : it->second;
    };
    std::optional<LayoutKind> kind = hints.kind;
    std::optional<Convention> conv = hints.convention;
    std::optional<CubeArrangement> arr = hints.arrangement;
    std::string reason = kind ? "given" : "";

    if (!kind && !meta("envmap:layout").empty()) {
        kind = parseLayoutName(meta("envmap:layout"));
        if (kind) reason = "envmap:layout metadata";
    }
    if (!conv && !meta("envmap:convention").empty()) {
        conv = parseConvention(meta("envmap:convention"));
        // envmap 0.1 wrote no version; its gl pictures were the mirror images of today's.
        if (conv == Convention::GL && meta("envmap:conventionVersion").empty())
            conv = Convention::LegacyGL;
    }
    if (!arr && !meta("envmap:arrangement").empty())
        arr = parseArrangement(meta("envmap:arrangement"));
    const std::string tf = meta("textureformat");
    if (!kind && tf == "LatLong Environment")
        kind = LayoutKind::LatLong, reason = "OpenEXR envmap attribute (latlong)";
    if (!kind && tf == "CubeFace Environment")
        kind = LayoutKind::Cube, reason = "OpenEXR envmap attribute (cube)";
    if ((tf == "LatLong Environment" || tf == "CubeFace Environment") && !conv)
        conv = Convention::OpenEXR;
    if (tf == "CubeFace Environment" && !arr && (!kind || *kind == LayoutKind::Cube))
        arr = CubeArrangement::OpenEXR;

    const int w = img.width, h = img.height;
    if (!kind) {
        std::vector<LayoutKind> candidates;
        if (w == 2 * h) {
            const bool discs =
                darkOutsideFraction(img, 0, h) > 0.9 && darkOutsideFraction(img, h, h) > 0.9;
            kind = discs ? LayoutKind::Paraboloid : LayoutKind::LatLong;
            reason = discs ? "2:1 aspect ratio, two discs" : "2:1 aspect ratio";
        } else if (w * 3 == h * 4 || w * 4 == h * 3 || w == 6 * h || h == 6 * w || w * 2 == h * 3) {
            kind = LayoutKind::Cube;
            reason = "cube aspect ratio";
        } else if (w == h) {
            const std::vector<LayoutKind> c = candidateLayouts(img);
            throw Error(ErrorKind::Input,
                        path +
                            (c[0] == LayoutKind::Angular ? ": square image with a dark outside"
                                                         : ": square image without a disc") +
                            ": could be " + layoutName(c[0]) + " or " + layoutName(c[1]),
                        Remedy::SourceLayout);
        } else {
            throw Error(ErrorKind::Input,
                        path + ": " + sizeText(img) +
                            " fits no layout (lat-long 2:1, cube 4:3 3:4 6:1 1:6 3:2, "
                            "square angular/mirrorball/octahedral, paraboloid 2:1)");
        }
    }
    s.kind = *kind;
    s.convention = conv.value_or(defaultConvention(arr.value_or(CubeArrangement::HCross)));
    s.arrangement = arr.value_or(CubeArrangement::HCross);
    fitLayout(s, arr.has_value(), path);
    det.reason = reason;
    return det;
}

std::vector<LayoutKind> candidateLayouts(const Image& img) {
    if (img.width != img.height || img.width == 0) return {};
    if (darkOutsideFraction(img, 0, img.width) > 0.9)
        return {LayoutKind::Angular, LayoutKind::MirrorBall};
    return {LayoutKind::Octahedral, LayoutKind::EqualAreaOctahedral};
}

void checkLayoutShape(int w, int h, const std::string& path, const LayoutHints& hints) {
    const std::string size = std::to_string(w) + "x" + std::to_string(h);
    if (hints.kind) {
        LayoutSpec s;
        s.kind = *hints.kind, s.width = w, s.height = h;
        s.arrangement = hints.arrangement.value_or(CubeArrangement::HCross);
        s.convention = hints.convention.value_or(defaultConvention(s.arrangement));
        fitLayout(s, hints.arrangement.has_value(), path);
        return;
    }
    const bool known = w == 2 * h || w * 3 == h * 4 || w * 4 == h * 3 || w == 6 * h || h == 6 * w ||
                       w * 2 == h * 3 || w == h;
    if (!known)
        throw Error(ErrorKind::Input,
                    path + ": " + size +
                        " fits no layout (lat-long 2:1, cube 4:3 3:4 6:1 1:6 3:2, "
                        "square angular/mirrorball/octahedral, paraboloid 2:1)");
}

void tagLayout(Image& img, const LayoutSpec& spec) {
    img.metadata["envmap:layout"] = layoutName(spec.kind);
    img.metadata["envmap:convention"] = conventionName(spec.convention);
    // Version 2: the physically right presets (docs/conventions.md); absent in 0.1's files.
    img.metadata["envmap:conventionVersion"] = "2";
    if (spec.kind == LayoutKind::Cube)
        img.metadata["envmap:arrangement"] = arrangementName(spec.arrangement);
    else
        img.metadata.erase("envmap:arrangement");
    // OpenEXR's envmap attribute promises OpenEXR's own conventions to every reader, so it
    // is written only where they hold.
    img.metadata.erase("textureformat");
    img.metadata.erase("oiio:sampleborder");
    if (spec.kind == LayoutKind::LatLong && spec.convention == Convention::OpenEXR)
        img.metadata["textureformat"] = "LatLong Environment",
        img.metadata["oiio:sampleborder"] = "1";
    if (spec.kind == LayoutKind::Cube && spec.arrangement == CubeArrangement::OpenEXR)
        img.metadata["textureformat"] = "CubeFace Environment",
        img.metadata["oiio:sampleborder"] = "1";
}

}  // namespace envmap
