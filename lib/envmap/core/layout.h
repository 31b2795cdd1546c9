// Environment-map layouts: exact maps between a unit direction and an image position.
//
// FRAME. Directions are unit vectors in a right-handed frame with +Y up, the frame of a
// camera (render, to-perspective: it looks along -Z with +X to its right). Every preset
// ("convention") is physically right in this frame: a picture layout (lat-long, cube
// faces) reads like a photograph from inside, a camera layout (angular, mirror ball) like
// a photograph of the probe from outside. The layouts' formulas below give a direction L
// in the file's own frame; the preset's fixed frame matrix P (conventionFrame) takes it
// to this frame. The default `gl` preset's picture formulas are OpenGL's, whose cube-map
// frame is left-handed (RenderMan's), so for lat-long and cube P mirrors x: the OpenGL
// "+X" face holds this frame's -X, which is what lies to the right of +Z. Lat-long <->
// cube pixels are therefore the ecosystem's (ffmpeg v360, cmft, py360convert) exactly,
// and both read like the place. docs/conventions.md has every preset and how each was
// checked against its tool.
//
// PIXELS. A position is a continuous pixel coordinate p = (x, y): x to the right, y down,
// row 0 at the top of the file. Pixel (i, j) covers [i, i+1) x [j, j+1) and its centre is
// (i + 0.5, j + 0.5), i.e. normalized ((i+0.5)/w, (j+0.5)/h). Edge-sampled conventions
// (OpenEXR) put the first and last pixel centres on the edges of the parameter domain, so
// their valid region is [0.5, w-0.5] x [0.5, h-0.5]; a border texel's solid angle is the
// part of its square inside that region (half, or a quarter at corners).
//
// LAT-LONG ("polar", equirectangular), gl formula, u = x/w, v = y/h:
//     phi = 2pi (u - 1/2), lat = pi (1/2 - v),
//     L = (sin phi cos lat, sin lat, cos phi cos lat), D = (-Lx, Ly, Lz) (P mirrors x)
//
//     u=0     0.25     0.5     0.75     1
//     +--------+--------+--------+--------+  v=0   +Y (north pole, whole top row)
//     |   -Z   |   +X   |   +Z   |   -X   |  v=1/2 equator (D, this frame)
//     +--------+--------+--------+--------+  v=1   -Y
//   Blender's equirect (Cycles: u = 1/2 - atan2(y, x)/2pi, v = acos(z)/pi from the top, in
//     Blender's Z-up frame, taken to this frame as glTF does: (x, y, z) -> (x, z, -y)): the
//     gl picture turned by yaw 90, D = Ry(90) (-Lx, Ly, Lz); its centre is Blender's +X.
//   openexr (OpenEXR ImfEnvmap.h LatLongMap, also OpenImageIO): +X at u = 0.25, the same
//     picture as gl up to half a texel: lon = pi (1 - 2u), D = (sin lon cos lat, sin lat,
//     cos lon cos lat), edge-sampled: u = (x - 0.5)/(w - 1), v = (y - 0.5)/(h - 1).
//   envmap0-gl, envmap0-zup: what envmap 0.1 wrote (files without envmap:conventionVersion):
//     the gl formula with P = I (the mirror image), and the Z-up polar formula
//     u = atan2(y', x')/2pi, v = acos(z')/pi with D = (x', z', -y') (Blender mirrored).
//
// CUBE, OpenGL face table (OpenGL 4.6 spec, table 8.19 "Selection of cube map images"):
//     major axis ma picks the face, s = (sc/|ma| + 1)/2, t = (tc/|ma| + 1)/2, t = 0 at the
//     top row of the face image:
//       +X: sc=-z tc=-y   -X: sc=+z tc=-y   +Y: sc=+x tc=+z
//       -Y: sc=+x tc=-z   +Z: sc=+x tc=-y   -Z: sc=-x tc=-y
//   Arrangements (faces unrotated unless noted; N = face size):
//     hcross 4x3        vcross 3x4            hstrip 6x1: +X -X +Y -Y +Z -Z
//        [+Y]              [+Y]               vstrip 1x6: the same, top to bottom
//     [-X][+Z][+X][-Z]  [-X][+Z][+X]          3x2:  [+X][-X][+Y]
//        [-Y]              [-Y]                     [-Y][+Z][-Z]
//                          [-Z] rotated 180 degrees (as HDR Shop writes it)
//     exr (OpenEXR ImfEnvmap.h CubeMap): N x 6N, faces stacked +X -X +Y -Y +Z -Z with
//       ImfEnvmap's in-face axes (in a face, with a = 2s-1, b = 2t-1, s along x, t down):
//       +X (1,-b,a)  -X (-1,-b,-a)  +Y (a,1,-b)  -Y (a,-1,b)  +Z (-a,-b,1)  -Z (a,-b,-1),
//       edge-sampled: s = (x - 0.5)/(N - 1).
//   Six separate face files are read into, and written from, the hstrip arrangement.
//   Presets: gl and ffmpeg take the face table through P (x mirrored); hdrshop and
//   envmap0-gl without it (HDR Shop's crosses are mirror images of the inside views).
//
// ANGULAR (Debevec light probe), square N x N, (a, b) in [-1, 1]^2 with a = 2x/N - 1 to
// the right and b = 1 - 2y/N up:  r = acos(Dz) / (pi sqrt(Dx^2 + Dy^2)), (a, b) = (Dx, Dy) r.
//     +-----------+
//     |    +Y     |      centre = +Z (view direction), rim r = 1 = -Z
//     | -X +Z +X  |      valid region: the inscribed disc
//     |    -Y     |
//     +-----------+
//
// MIRROR BALL (OpenGL sphere map), square, same (a, b): view vector V = (0, 0, 1),
// N = (R + V)/|R + V|, (a, b) = (Nx, Ny). Centre +Z, rim -Z. Equal-area in (a, b):
// dOmega = 4 da db. This is the picture of a mirror sphere taken from far along +Z (P = I);
// the ffmpeg preset is its mirror image (v360's "ball"), P mirrors x.
//
// DUAL PARABOLOID (Heidrich-Seidel), 2N x N, front half on the left, back on the right,
// per half (a, b) as above: front (Dz >= 0) a = Dx/(1 + Dz), b = Dy/(1 + Dz); back
// a = Dx/(1 - Dz), b = Dy/(1 - Dz). Valid: the disc of each half.
//
// OCTAHEDRAL and EQUAL-AREA OCTAHEDRAL, square N x N, pbrt-v4 literally:
// p = (x/N, y/N) with y counted from the top row, (u, v) = 2p - 1;
//     octahedral: D = normalize(u, v, 1 - |u| - |v|), folded for |u| + |v| > 1 to
//       ((1 - |v|) sgn u, (1 - |u|) sgn v, 1 - |u| - |v|);
//     equal-area: D = EqualAreaSquareToSphere(p) (Clarberg 2008, pbrt-v4 util/math.cpp),
//       every texel exactly 4pi / N^2.
//     Both wrap by mirroring: (1 + e, v) is the neighbour of (1 - e, -v).
//
// ORIENTATION. The world direction is D = R F P L, where P is the preset's frame, F mirrors
// x when `flip` is set (the inside/outside view) and R = Ry(yaw) Rx(pitch) Rz(roll)
// (degrees, right-handed about +Y, +X, +Z).
//
// Errors: every library function reports failure by throwing envmap::Error (see error.h).
#pragma once

#include <envmap/core/vec.h>

#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace envmap {

enum class LayoutKind {
    LatLong,
    Cube,
    Angular,
    MirrorBall,
    Paraboloid,
    Octahedral,
    EqualAreaOctahedral
};

// Presets named after the tools whose files they read and write exactly (the table in
// docs/conventions.md says how each was checked). GL is the default; the two envmap0
// presets read files written by envmap 0.1, whose pictures were mirror images.
enum class Convention { GL, FFmpeg, OpenEXR, Blender, HDRShop, ThreeJS, LegacyGL, LegacyZUp };

enum class CubeArrangement { HCross, VCross, HStrip, VStrip, Grid3x2, OpenEXR };

const char* layoutName(LayoutKind kind);  // "latlong", "cube", ..., "octahedral-equal-area"
std::optional<LayoutKind> parseLayoutName(const std::string& name);
std::vector<std::string> layoutNames();
const std::vector<LayoutKind>& allLayoutKinds();
const char* conventionName(Convention c);  // "gl", "ffmpeg", "openexr", "blender", ...
std::optional<Convention> parseConvention(const std::string& name);  // names and aliases
std::vector<std::string> conventionNames();                          // the canonical names
const char* arrangementName(CubeArrangement a);                      // "hcross", ..., "3x2", "exr"
std::optional<CubeArrangement> parseArrangement(const std::string& name);
std::vector<std::string> arrangementNames();
// The defaults each implies when only the other is given: OpenEXR's cube arrangement and
// its preset go together (openexr <-> exr); otherwise gl and hcross.
Convention defaultConvention(CubeArrangement a);
CubeArrangement defaultArrangement(Convention c);

struct Orientation {
    double yawDeg = 0, pitchDeg = 0, rollDeg = 0;
    bool flip = false;
    Mat3 matrix() const;  // R F
    bool isIdentity() const { return !flip && yawDeg == 0 && pitchDeg == 0 && rollDeg == 0; }
};

struct LayoutSpec {
    LayoutKind kind = LayoutKind::LatLong;
    int width = 0, height = 0;  // of the whole image
    Convention convention = Convention::GL;
    CubeArrangement arrangement = CubeArrangement::HCross;  // cube only
    Orientation orientation;
    // Pyramid levels of edge-sampled layouts are centre-sampled (see Layout::resized).
    bool forceCentreSampled = false;

    // OpenEXR's edge sampling applies to the openexr lat-long and the exr cube arrangement.
    bool edgeSampled() const {
        return !forceCentreSampled &&
               ((kind == LayoutKind::LatLong && convention == Convention::OpenEXR) ||
                (kind == LayoutKind::Cube && arrangement == CubeArrangement::OpenEXR));
    }

    // The preset's fixed frame P (see FRAME above). Throws Error(Usage) when the preset has
    // no such layout or conflicts with the arrangement (gl with exr, openexr with a cross).
    Mat3 conventionFrame() const;

    // Image size for a layout at a "size" (face / disc / hemisphere / square side; for
    // lat-long the height, width = 2 * size).
    static LayoutSpec withSize(LayoutKind kind, int size, Convention c = Convention::GL,
                               CubeArrangement a = CubeArrangement::HCross);
    // The layout's characteristic size: cube face, disc or square side, lat-long height.
    int size() const;
    std::string describe() const;  // e.g. "cube (hcross, 256 px faces)"
};

class Layout {
  public:
    explicit Layout(const LayoutSpec& spec);
    virtual ~Layout() = default;
    Layout(const Layout&) = delete;
    Layout& operator=(const Layout&) = delete;

    const LayoutSpec& spec() const { return spec_; }
    int width() const { return spec_.width; }
    int height() const { return spec_.height; }

    // Position -> world direction; false (and *d untouched) outside the valid region.
    bool direction(Vec2 p, Vec3* d) const;
    // World direction (unit) -> position. Every layout here covers the whole sphere, so
    // every direction has a position, inside the valid region.
    Vec2 position(Vec3 d) const;
    bool inside(Vec2 p) const { return localInside(p); }
    // position() for texture lookups: may trade exactness for speed (lat-long uses a
    // polynomial atan2 good to 2e-8 rad, i.e. 1e-4 texel at 16K).
    Vec2 lookupPosition(Vec3 d) const { return localLookupPosition(toLocal(d)); }

    // dD/dp at p (inside the valid region), world frame.
    Jacobian jacobian(Vec2 p) const;
    // direction() and jacobian() at once (one chart and face computation); false outside.
    bool directionAndJacobian(Vec2 p, Vec3* d, Jacobian* j) const;
    // For a filter tap at q, evaluated with chart c's formula: the direction and the area
    // element (0 when q is outside the valid region: the tap is skipped).
    double tap(Vec2 q, int c, Vec3* d) const;
    // dD/dp at position(d), computed from d where that is cheaper (no trigonometry).
    Jacobian jacobianAt(Vec3 d) const;
    // Solid angle per pixel^2 at p: |dD/dx x dD/dy|.
    double areaElement(Vec2 p) const { return localAreaElement(p); }
    // Exact solid angle of texel (i, j): the integral of the area element over the part of
    // the texel's square inside the valid region (closed forms where they exist).
    virtual double texelSolidAngle(int i, int j) const = 0;
    // Solid angles of a whole row (overridden where neighbours share work).
    virtual void rowSolidAngles(int j, double* out) const;

    // --- support for filtered lookups across edges ---
    // Chart (face, hemisphere) containing p; layouts with one chart return 0.
    virtual int chart(Vec2 p) const { return (void)p, 0; }
    // The chart's formula continued beyond its edge, world frame: for a point just outside
    // chart c this is the direction of the neighbouring surface point, so a texel centre
    // outside the chart can be looked up by direction.
    Vec3 extendedDirection(Vec2 p, int c) const;
    // True when texels (i0..i0+1, j0..j0+1) all exist, are valid and lie in one chart, so a
    // bilinear lookup may read them directly.
    virtual bool blockInterior(int i0, int j0) const;
    // The nearest point of the valid region to p, within p's chart (p itself when inside):
    // where a rim texel that overlaps the region by a sliver is evaluated.
    virtual Vec2 nearestValid(Vec2 p) const { return p; }
    // True when texel (i, j) lies partly outside the valid region (edge-sampled borders,
    // disc rims): its average is over the part inside, which one central tap misses.
    virtual bool texelPartial(int i, int j) const;
    // True where dD/dp diverges at the rim (the mirror ball): first-order footprints
    // underestimate texels there.
    virtual bool singularRim() const { return false; }
    // The inverse of extendedDirection: the position of world direction d in chart c's
    // formula continued beyond the chart, for the exact area filter's texels that straddle
    // a chart edge. False where the layout has no such continuation or c's formula cannot
    // reach d (a cube face's gnomonic plane holds only the half-space in front of it).
    bool extendedPosition(Vec3 d, int c, Vec2* p) const {
        return localExtendedPosition(toLocal(d), c, p);
    }
    // The rectangle [x0, x1] x [y0, y1] of chart c's valid region, where the layout
    // provides extendedPosition (false otherwise).
    virtual bool chartRect(int c, double* x0, double* y0, double* x1, double* y1) const {
        return (void)c, (void)x0, (void)y0, (void)x1, (void)y1, false;
    }
    // The same layout at another image size, centre-sampled (pyramid levels).
    std::unique_ptr<Layout> resized(int width, int height) const;
    // Largest k such that the layout exists at (width >> k, height >> k) exactly.
    int maxPyramidLevels() const;

  protected:
    virtual bool localDirection(Vec2 p, Vec3* d) const = 0;
    virtual Vec2 localPosition(Vec3 d) const = 0;
    virtual Vec2 localLookupPosition(Vec3 d) const { return localPosition(d); }
    virtual Jacobian localJacobianAt(Vec3 d) const { return localJacobian(localPosition(d)); }
    virtual bool localDirectionAndJacobian(Vec2 p, Vec3* d, Jacobian* j) const {
        if (!localDirection(p, d)) return false;
        *j = localJacobian(p);
        return true;
    }
    virtual double localTap(Vec2 q, int c, Vec3* d) const {
        if (!localInside(q)) return 0.0;
        *d = localExtended(q, c);
        return localAreaElement(q);
    }
    virtual bool localExtendedPosition(Vec3 d, int c, Vec2* p) const {
        return (void)d, (void)c, (void)p, false;
    }
    virtual bool localInside(Vec2 p) const = 0;
    virtual Vec3 localExtended(Vec2 p, int c) const = 0;
    // Default: central differences of localExtended (double; error ~1e-10 relative).
    virtual Jacobian localJacobian(Vec2 p) const;
    virtual double localAreaElement(Vec2 p) const;

    LayoutSpec spec_;

  private:
    // The frame R F P as a matrix, with the two cases every default conversion takes
    // (identity for camera layouts, a mirrored x for gl pictures) kept off the multiply.
    enum class Frame { Identity, MirrorX, General };
    Vec3 toWorld(Vec3 v) const {
        return frame_ == Frame::Identity  ? v
               : frame_ == Frame::MirrorX ? Vec3{-v.x, v.y, v.z}
                                          : toWorld_ * v;
    }
    Vec3 toLocal(Vec3 v) const {
        return frame_ == Frame::Identity  ? v
               : frame_ == Frame::MirrorX ? Vec3{-v.x, v.y, v.z}
                                          : toLocal_ * v;
    }
    Mat3 toWorld_, toLocal_;
    Frame frame_ = Frame::Identity;
};

// Builds the layout for a spec; throws Error when the size does not fit the layout (e.g.
// a 4:3 cross whose width is not a multiple of 4).
std::unique_ptr<Layout> makeLayout(const LayoutSpec& spec);

// Angular size (radians) of a layout's texel at its centre direction (+Z in its frame):
// the square root of the area element there.
double centreTexelAngle(const Layout& L);

}  // namespace envmap
