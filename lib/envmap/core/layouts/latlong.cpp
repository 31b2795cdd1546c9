// Lat-long (equirectangular) layout; conventions in envmap/layout.h.
#include <envmap/core/detail/fast_math.h>
#include <envmap/core/error.h>
#include <envmap/core/layouts/factories.h>

#include <algorithm>
#include <cmath>
#include <string>

namespace envmap::detail {
namespace {

// Every lat-long style is D = (sin a cos lat, sin lat, cos a cos lat) with longitude angle
// a = a0 + a1 u and lat = pi (1/2 - v); styles differ in (a0, a1):
//   gl      a = 2pi u - pi   (u = 0.75 is L = +X; the preset frame then mirrors x)
//   openexr a = pi - 2pi u   (OpenEXR LatLongMap: u = 0.25 is +X)
//   envmap0-zup a = 2pi u + pi/2 (the Z-up polar formula u = atan2(y', x')/2pi in Y-up)
// (the gl formula also serves ffmpeg, blender and envmap0-gl: they differ only in P)
class LatLong final : public Layout {
  public:
    explicit LatLong(const LayoutSpec& s) : Layout(s) {
        if (s.width != 2 * s.height)
            throw Error(ErrorKind::Usage, "lat-long needs a 2:1 image, got " +
                                              std::to_string(s.width) + "x" +
                                              std::to_string(s.height));
        edge_ = s.edgeSampled();
        if (edge_ && (s.width < 2 || s.height < 2))
            throw Error(ErrorKind::Usage, "edge-sampled lat-long needs at least 2x2 pixels");
        off_ = edge_ ? 0.5 : 0.0;
        sx_ = edge_ ? s.width - 1 : s.width;
        sy_ = edge_ ? s.height - 1 : s.height;
        if (s.convention == Convention::OpenEXR)
            a0_ = kPi, a1_ = -2 * kPi;
        else if (s.convention == Convention::LegacyZUp)
            a0_ = 0.5 * kPi, a1_ = 2 * kPi;
        else
            a0_ = -kPi, a1_ = 2 * kPi;
    }

    double texelSolidAngle(int i, int j) const override {
        const double x0 = std::max<double>(i, off_), x1 = std::min<double>(i + 1, width() - off_);
        const double y0 = std::max<double>(j, off_), y1 = std::min<double>(j + 1, height() - off_);
        if (x1 <= x0 || y1 <= y0) return 0.0;
        const double dA = std::abs(a1_) * (x1 - x0) / sx_;
        return dA * (std::sin(lat(y0)) - std::sin(lat(y1)));
    }

    void rowSolidAngles(int j, double* out) const override {
        const double inner = texelSolidAngle(width() / 2, j);
        for (int i = 0; i < width(); ++i) out[i] = inner;
        if (edge_)
            out[0] = texelSolidAngle(0, j), out[width() - 1] = texelSolidAngle(width() - 1, j);
    }

    bool texelPartial(int i, int j) const override {
        return edge_ && (i == 0 || j == 0 || i == width() - 1 || j == height() - 1);
    }

    bool blockInterior(int i0, int j0) const override {
        return i0 >= 0 && j0 >= 0 && i0 + 1 < width() && j0 + 1 < height();
    }

  protected:
    double lat(double y) const { return kPi * (0.5 - (y - off_) / sy_); }
    double lon(double x) const { return a0_ + a1_ * (x - off_) / sx_; }

    bool localInside(Vec2 p) const override {
        return p.x >= off_ && p.x <= width() - off_ && p.y >= off_ && p.y <= height() - off_;
    }
    bool localDirection(Vec2 p, Vec3* d) const override {
        if (!localInside(p)) return false;
        *d = localExtended(p, 0);
        return true;
    }
    Vec3 localExtended(Vec2 p, int) const override {
        // Past the poles cos(lat) < 0 continues onto longitude + pi, past the seam the
        // longitude is periodic: the formula itself is the wrap.
        const double a = lon(p.x), l = lat(p.y);
        const double cl = std::cos(l);
        return {std::sin(a) * cl, std::sin(l), std::cos(a) * cl};
    }
    Vec2 localPosition(Vec3 d) const override {
        const double a = std::atan2(d.x, d.z);
        const double l = std::atan2(d.y, std::hypot(d.x, d.z));
        double u = (a - a0_) / a1_;
        u -= std::floor(u);
        const double v = 0.5 - l / kPi;
        return {u * sx_ + off_, v * sy_ + off_};
    }
    Vec2 localLookupPosition(Vec3 d) const override {
        const double a = fastAtan2(d.x, d.z);
        const double l = fastAtan2(d.y, std::sqrt(d.x * d.x + d.z * d.z));
        double u = (a - a0_) / a1_;
        u -= std::floor(u);
        return {u * sx_ + off_, (0.5 - l / kPi) * sy_ + off_};
    }
    // The same derivative as localJacobian, from D itself: cos(lat) = |(Dx, Dz)|,
    // (sin a, cos a) = (Dx, Dz)/cos(lat), sin(lat) = Dy.
    Jacobian localJacobianAt(Vec3 d) const override {
        const double da = a1_ / sx_, dl = -kPi / sy_;
        const double cl = std::sqrt(d.x * d.x + d.z * d.z);
        if (cl < 1e-300) return localJacobian(localPosition(d));
        const double sa = d.x / cl, ca = d.z / cl, sl = d.y;
        return {{da * d.z, 0.0, -da * d.x}, {-dl * sa * sl, dl * cl, -dl * ca * sl}};
    }
    Jacobian localJacobian(Vec2 p) const override {
        const double a = lon(p.x), l = lat(p.y);
        const double da = a1_ / sx_, dl = -kPi / sy_;
        const double ca = std::cos(a), sa = std::sin(a), cl = std::cos(l), sl = std::sin(l);
        return {{da * ca * cl, 0.0, -da * sa * cl}, {-dl * sa * sl, dl * cl, -dl * ca * sl}};
    }
    double localAreaElement(Vec2 p) const override {
        return std::abs(a1_ / sx_) * (kPi / sy_) * std::max(0.0, std::cos(lat(p.y)));
    }

  private:
    bool edge_;
    double off_, sx_, sy_, a0_ = 0, a1_ = 0;
};

}  // namespace

std::unique_ptr<Layout> makeLatLong(const LayoutSpec& spec) {
    return std::make_unique<LatLong>(spec);
}

}  // namespace envmap::detail
