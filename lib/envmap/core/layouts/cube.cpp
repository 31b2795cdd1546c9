// Cube-map layout: six faces in one image, in any of the arrangements of envmap/layout.h.
#include <envmap/core/error.h>
#include <envmap/core/layouts/factories.h>
#include <envmap/core/solid_angle.h>

#include <algorithm>
#include <cmath>
#include <string>

namespace envmap::detail {
namespace {

// A face's axes: direction[ma] = maSign, direction[sc] = scSign * sc,
// direction[tc] = tcSign * tc, with (sc, tc) in [-1, 1] and t = 0 at the face's top row.
struct FaceAxes {
    int ma, maSign, sc, scSign, tc, tcSign;
};
// OpenGL cube-map face table (OpenGL 4.6 spec, table 8.19), faces +X -X +Y -Y +Z -Z.
constexpr FaceAxes kGLFaces[6] = {
    {0, +1, 2, -1, 1, -1}, {0, -1, 2, +1, 1, -1}, {1, +1, 0, +1, 2, +1},
    {1, -1, 0, +1, 2, -1}, {2, +1, 0, +1, 1, -1}, {2, -1, 0, -1, 1, -1},
};
// OpenEXR ImfEnvmap.cpp CubeMap::direction with pixelPosition's in-face flips, rewritten
// per face in image axes (checked against libOpenEXR in tests/unit/test_openexr_compat.cpp).
constexpr FaceAxes kExrFaces[6] = {
    {0, +1, 2, +1, 1, -1}, {0, -1, 2, -1, 1, -1}, {1, +1, 0, +1, 2, -1},
    {1, -1, 0, +1, 2, +1}, {2, +1, 0, -1, 1, -1}, {2, -1, 0, +1, 1, -1},
};

struct Cell {
    int cx, cy;
    bool rot180;
};

struct Arrangement {
    int cellsX, cellsY;
    Cell faces[6];
};

Arrangement arrangementTable(CubeArrangement a) {
    switch (a) {
        case CubeArrangement::HCross:
            return {4,
                    3,
                    {{2, 1, false},
                     {0, 1, false},
                     {1, 0, false},
                     {1, 2, false},
                     {1, 1, false},
                     {3, 1, false}}};
        case CubeArrangement::VCross:
            return {3,
                    4,
                    {{2, 1, false},
                     {0, 1, false},
                     {1, 0, false},
                     {1, 2, false},
                     {1, 1, false},
                     {1, 3, true}}};
        case CubeArrangement::HStrip:
            return {6,
                    1,
                    {{0, 0, false},
                     {1, 0, false},
                     {2, 0, false},
                     {3, 0, false},
                     {4, 0, false},
                     {5, 0, false}}};
        case CubeArrangement::VStrip:
        case CubeArrangement::OpenEXR:
            return {1,
                    6,
                    {{0, 0, false},
                     {0, 1, false},
                     {0, 2, false},
                     {0, 3, false},
                     {0, 4, false},
                     {0, 5, false}}};
        case CubeArrangement::Grid3x2:
            return {3,
                    2,
                    {{0, 0, false},
                     {1, 0, false},
                     {2, 0, false},
                     {0, 1, false},
                     {1, 1, false},
                     {2, 1, false}}};
    }
    return {};
}

// F(a, b) = atan2(ab, sqrt(a^2 + b^2 + 1)): the solid angle of the face rectangle [0,a]x[0,b]
// seen from the cube centre; texel solid angles are its corner differences.
double cornerArea(double a, double b) {
    return std::atan2(a * b, std::sqrt(a * a + b * b + 1));
}

class Cube final : public Layout {
  public:
    explicit Cube(const LayoutSpec& s)
        : Layout(s),
          arr_(arrangementTable(s.arrangement)),
          n_(s.width / arr_.cellsX),
          faceCache_(std::max(1, n_), [this](int i, int j) { return faceTexelSolidAngle(i, j); }) {
        if (n_ < 1 || n_ * arr_.cellsX != s.width || n_ * arr_.cellsY != s.height)
            throw Error(ErrorKind::Usage,
                        std::string("cube ") + arrangementName(s.arrangement) + " needs a " +
                            std::to_string(arr_.cellsX) + ":" + std::to_string(arr_.cellsY) +
                            " image of square faces, got " + std::to_string(s.width) + "x" +
                            std::to_string(s.height));
        invN_ = 1.0 / n_;
        edge_ = s.edgeSampled();
        if (edge_ && n_ < 2) throw Error(ErrorKind::Usage, "edge-sampled cube needs faces >= 2 px");
        axes_ = s.arrangement == CubeArrangement::OpenEXR ? kExrFaces : kGLFaces;
        off_ = edge_ ? 0.5 : 0.0;
        sn_ = edge_ ? n_ - 1 : n_;
        for (int c = 0; c < arr_.cellsX * arr_.cellsY; ++c) cellFace_[c] = -1;
        for (int f = 0; f < 6; ++f)
            cellFace_[arr_.faces[f].cy * arr_.cellsX + arr_.faces[f].cx] = f;
    }

    int faceSize() const { return n_; }

    int chart(Vec2 p) const override {
        if (p.x < 0 || p.y < 0 || p.x >= width() || p.y >= height()) return -1;
        return cellFace_[static_cast<int>(p.y * invN_) * arr_.cellsX +
                         static_cast<int>(p.x * invN_)];
    }

    double texelSolidAngle(int i, int j) const override {
        const int f = chart({i + 0.5, j + 0.5});
        if (f < 0) return 0.0;
        // Every face has the same texel solid angles, symmetric under the face's mirror
        // and diagonal symmetries: computed once per canonical texel.
        return faceCache_.get(i - n_ * (i / n_), j - n_ * (j / n_));
    }

    void rowSolidAngles(int j, double* out) const override {
        const int cy = j / n_, fj = j - n_ * cy;
        for (int cx = 0; cx < arr_.cellsX; ++cx) {
            double* o = out + static_cast<size_t>(cx) * n_;
            if (cellFace_[cy * arr_.cellsX + cx] < 0)
                std::fill(o, o + n_, 0.0);
            else
                faceCache_.row(fj, o);
        }
    }

    double faceTexelSolidAngle(int fi, int fj) const {
        const double fx = fi, fy = fj;
        const double x0 = std::max(fx, off_), x1 = std::min(fx + 1, n_ - off_);
        const double y0 = std::max(fy, off_), y1 = std::min(fy + 1, n_ - off_);
        if (x1 <= x0 || y1 <= y0) return 0.0;
        const double a0 = toFace(x0), a1 = toFace(x1), b0 = toFace(y0), b1 = toFace(y1);
        return cornerArea(a1, b1) - cornerArea(a0, b1) - cornerArea(a1, b0) + cornerArea(a0, b0);
    }

    bool texelPartial(int i, int j) const override {
        if (!edge_) return false;
        const int fi = i % n_, fj = j % n_;
        return fi == 0 || fj == 0 || fi == n_ - 1 || fj == n_ - 1;
    }

    bool blockInterior(int i0, int j0) const override {
        if (i0 < 0 || j0 < 0 || i0 + 1 >= width() || j0 + 1 >= height()) return false;
        const int cx = i0 / n_, cy = j0 / n_;
        if ((i0 + 1) / n_ != cx || (j0 + 1) / n_ != cy) return false;
        return cellFace_[cy * arr_.cellsX + cx] >= 0;
    }

    bool chartRect(int f, double* x0, double* y0, double* x1, double* y1) const override {
        if (f < 0 || f > 5) return false;
        const Cell& c = arr_.faces[f];
        *x0 = c.cx * n_ + off_, *y0 = c.cy * n_ + off_;
        *x1 = (c.cx + 1) * n_ - off_, *y1 = (c.cy + 1) * n_ - off_;
        return true;
    }

  protected:
    double toFace(double f) const { return 2.0 * (f - off_) / sn_ - 1.0; }

    // Gnomonic projection onto face f's plane, continued beyond the face: straight lines
    // there are great circles, so a polygon split at a face edge splits alike in both
    // faces. Directions within about 84 degrees of the face's axis only.
    bool localExtendedPosition(Vec3 d, int f, Vec2* p) const override {
        if (f < 0 || f > 5) return false;
        const FaceAxes& a = axes_[f];
        const double ma = a.maSign * d[a.ma];
        if (!(ma > 0.1 * length(d))) return false;
        const double sc = a.scSign * d[a.sc] / ma, tc = a.tcSign * d[a.tc] / ma;
        double fx = 0.5 * (sc + 1.0) * sn_ + off_, fy = 0.5 * (tc + 1.0) * sn_ + off_;
        const Cell& c = arr_.faces[f];
        if (c.rot180) fx = n_ - fx, fy = n_ - fy;
        *p = {c.cx * n_ + fx, c.cy * n_ + fy};
        return true;
    }

    // In-face coordinates (sc, tc) of p relative to face f's cell (beyond [-1,1] outside it).
    void faceCoords(Vec2 p, int f, double* sc, double* tc) const {
        const Cell& c = arr_.faces[f];
        double fx = p.x - c.cx * n_, fy = p.y - c.cy * n_;
        if (c.rot180) fx = n_ - fx, fy = n_ - fy;
        *sc = toFace(fx);
        *tc = toFace(fy);
    }

    Vec3 faceVector(int f, double sc, double tc) const {
        const FaceAxes& a = axes_[f];
        double v[3];
        v[a.ma] = a.maSign;
        v[a.sc] = a.scSign * sc;
        v[a.tc] = a.tcSign * tc;
        return {v[0], v[1], v[2]};
    }

    bool localInside(Vec2 p) const override {
        const int f = chart(p);
        if (f < 0) return false;
        if (!edge_) return true;
        const double fx = p.x - n_ * std::floor(p.x / n_), fy = p.y - n_ * std::floor(p.y / n_);
        return fx >= off_ && fx <= n_ - off_ && fy >= off_ && fy <= n_ - off_;
    }
    bool localDirection(Vec2 p, Vec3* d) const override {
        if (!localInside(p)) return false;
        *d = localExtended(p, chart(p));
        return true;
    }
    Vec3 localExtended(Vec2 p, int f) const override {
        if (f < 0) f = 0;
        double sc, tc;
        faceCoords(p, f, &sc, &tc);
        return normalize(faceVector(f, sc, tc));
    }
    Vec2 localPosition(Vec3 d) const override {
        const double ax = std::abs(d.x), ay = std::abs(d.y), az = std::abs(d.z);
        int f;
        if (ax >= ay && ax >= az)
            f = d.x >= 0 ? 0 : 1;
        else if (ay >= az)
            f = d.y >= 0 ? 2 : 3;
        else
            f = d.z >= 0 ? 4 : 5;
        const FaceAxes& a = axes_[f];
        const double v[3] = {d.x, d.y, d.z};  // indexed without Vec3's branches
        const double ma = std::abs(v[a.ma]);
        const double sc = std::clamp(a.scSign * v[a.sc] / ma, -1.0, 1.0);
        const double tc = std::clamp(a.tcSign * v[a.tc] / ma, -1.0, 1.0);
        double fx = 0.5 * (sc + 1.0) * sn_ + off_, fy = 0.5 * (tc + 1.0) * sn_ + off_;
        const Cell& c = arr_.faces[f];
        if (c.rot180) fx = n_ - fx, fy = n_ - fy;
        // Keep the position inside its own face's cell (a direction on an edge must not
        // land on the neighbouring cell's first column).
        const double x0 = c.cx * n_, y0 = c.cy * n_;
        double x = x0 + fx, y = y0 + fy;
        if (x >= x0 + n_) x = std::nextafter(x0 + n_, 0.0);
        if (y >= y0 + n_) y = std::nextafter(y0 + n_, 0.0);
        return {x, y};
    }
    bool localDirectionAndJacobian(Vec2 p, Vec3* d, Jacobian* j) const override {
        const int f = chart(p);
        if (f < 0 || (edge_ && !localInside(p))) return false;
        double sc, tc;
        faceCoords(p, f, &sc, &tc);
        *j = faceJacobian(f, sc, tc, d);
        return true;
    }
    double localTap(Vec2 q, int c, Vec3* d) const override {
        double sc, tc;
        faceCoords(q, c, &sc, &tc);
        // A tap is valid in any face's cell, and on the closed square of its own face c:
        // a texel corner on the image border or beside an empty cross cell is inside.
        const bool onFace = std::abs(sc) <= 1 && std::abs(tc) <= 1;
        if ((chart(q) < 0 && !onFace) || (edge_ && !localInside(q) && !onFace)) return 0.0;
        const Vec3 v = faceVector(c, sc, tc);
        const double r2 = dot(v, v), inv = 1.0 / std::sqrt(r2);
        *d = inv * v;
        const double k = 2.0 / sn_;
        return k * k * inv / r2;
    }
    Jacobian localJacobian(Vec2 p) const override {
        int f = chart(p);
        if (f < 0) f = 0;
        double sc, tc;
        faceCoords(p, f, &sc, &tc);
        Vec3 d;
        return faceJacobian(f, sc, tc, &d);
    }
    Jacobian faceJacobian(int f, double sc, double tc, Vec3* dir) const {
        const Vec3 v = faceVector(f, sc, tc);
        const double len = length(v);
        const Vec3 d = (1.0 / len) * v;
        *dir = d;
        const FaceAxes& a = axes_[f];
        Vec3 esc{}, etc{};
        (a.sc == 0 ? esc.x : a.sc == 1 ? esc.y : esc.z) = a.scSign;
        (a.tc == 0 ? etc.x : a.tc == 1 ? etc.y : etc.z) = a.tcSign;
        const double k = (arr_.faces[f].rot180 ? -2.0 : 2.0) / sn_;
        const Vec3 dsc = (1.0 / len) * (esc - dot(d, esc) * d);
        const Vec3 dtc = (1.0 / len) * (etc - dot(d, etc) * d);
        return {k * dsc, k * dtc};
    }
    double localAreaElement(Vec2 p) const override {
        int f = chart(p);
        if (f < 0) return 0.0;
        double sc, tc;
        faceCoords(p, f, &sc, &tc);
        const double r2 = 1.0 + sc * sc + tc * tc;
        const double k = 2.0 / sn_;
        return k * k / (r2 * std::sqrt(r2));
    }

  private:
    Arrangement arr_;
    int n_;
    double invN_ = 1.0;
    SymmetricTexelCache faceCache_;
    const FaceAxes* axes_;
    bool edge_;
    double off_, sn_;
    int cellFace_[12];
};

}  // namespace

std::unique_ptr<Layout> makeCube(const LayoutSpec& spec) {
    return std::make_unique<Cube>(spec);
}

}  // namespace envmap::detail
