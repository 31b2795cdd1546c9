#include <envmap/core/detail/name_table.h>
#include <envmap/core/error.h>
#include <envmap/core/layout.h>
#include <envmap/core/layouts/factories.h>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>

namespace envmap {
namespace {

constexpr Named<LayoutKind> kLayouts[] = {
    {LayoutKind::LatLong, "latlong", {"lat-long", "equirect", "equirectangular", "polar"}},
    {LayoutKind::Cube, "cube", {"cubemap", "cube-map"}},
    {LayoutKind::Angular, "angular", {"lightprobe", "light-probe"}},
    {LayoutKind::MirrorBall, "mirrorball", {"mirror-ball", "spheremap", "sphere-map"}},
    {LayoutKind::Paraboloid, "paraboloid", {"dual-paraboloid"}},
    {LayoutKind::Octahedral, "octahedral", {"octahedron"}},
    {LayoutKind::EqualAreaOctahedral, "octahedral-equal-area", {"equal-area-octahedral"}},
};

constexpr Named<Convention> kConventions[] = {
    {Convention::GL, "gl", {"opengl", "cmft", "py360convert"}},
    {Convention::FFmpeg, "ffmpeg", {"v360"}},
    {Convention::OpenEXR, "openexr", {"exr", "oiio", "openimageio"}},
    {Convention::Blender, "blender", {"cycles"}},
    {Convention::HDRShop, "hdrshop"},
    {Convention::ThreeJS, "threejs", {"three", "three.js"}},
    {Convention::LegacyGL, "envmap0-gl"},
    {Convention::LegacyZUp, "envmap0-zup", {"zup", "z-up"}},
};

constexpr Named<CubeArrangement> kArrangements[] = {
    {CubeArrangement::HCross, "hcross"}, {CubeArrangement::VCross, "vcross"},
    {CubeArrangement::HStrip, "hstrip"}, {CubeArrangement::VStrip, "vstrip"},
    {CubeArrangement::Grid3x2, "3x2"},   {CubeArrangement::OpenEXR, "exr"},
};

}  // namespace

const char* layoutName(LayoutKind kind) {
    return nameIn(kLayouts, kind);
}
std::optional<LayoutKind> parseLayoutName(const std::string& name) {
    return parseIn(kLayouts, name);
}
std::vector<std::string> layoutNames() {
    return namesIn(kLayouts);
}

const std::vector<LayoutKind>& allLayoutKinds() {
    static const std::vector<LayoutKind> all = [] {
        std::vector<LayoutKind> v;
        for (const auto& e : kLayouts) v.push_back(e.value);
        return v;
    }();
    return all;
}

const char* conventionName(Convention c) {
    return nameIn(kConventions, c);
}
std::optional<Convention> parseConvention(const std::string& name) {
    return parseIn(kConventions, name);
}
std::vector<std::string> conventionNames() {
    return namesIn(kConventions);
}

const char* arrangementName(CubeArrangement a) {
    return nameIn(kArrangements, a);
}
std::optional<CubeArrangement> parseArrangement(const std::string& name) {
    return parseIn(kArrangements, name);
}
std::vector<std::string> arrangementNames() {
    return namesIn(kArrangements);
}

namespace {
Mat3 mirrorXMatrix() {
    Mat3 m;
    m.m[0][0] = -1;
    return m;
}
}  // namespace

Mat3 Orientation::matrix() const {
    const double d2r = kPi / 180.0;
    Mat3 r = Mat3::rotationY(yawDeg * d2r) * Mat3::rotationX(pitchDeg * d2r) *
             Mat3::rotationZ(rollDeg * d2r);
    return flip ? r * mirrorXMatrix() : r;
}

namespace {
// Cells (columns, rows) of each cube arrangement.
void cubeCells(CubeArrangement a, int* cx, int* cy) {
    *cx = 1, *cy = 6;
    switch (a) {
        case CubeArrangement::HCross:
            *cx = 4, *cy = 3;
            return;
        case CubeArrangement::VCross:
            *cx = 3, *cy = 4;
            return;
        case CubeArrangement::HStrip:
            *cx = 6, *cy = 1;
            return;
        case CubeArrangement::VStrip:
        case CubeArrangement::OpenEXR:
            *cx = 1, *cy = 6;
            return;
        case CubeArrangement::Grid3x2:
            *cx = 3, *cy = 2;
            return;
    }
}
}  // namespace

LayoutSpec LayoutSpec::withSize(LayoutKind kind, int size, Convention c, CubeArrangement a) {
    // 2^20 texels a side: 16x a 16K lat-long's width, and products of sides within int64.
    constexpr long long kMaxSide = 1 << 20;
    long long cellsX = 1, cellsY = 1;
    if (kind == LayoutKind::LatLong || kind == LayoutKind::Paraboloid) cellsX = 2;
    if (kind == LayoutKind::Cube) {
        int cx, cy;
        cubeCells(a, &cx, &cy);
        cellsX = cx, cellsY = cy;
    }
    if (size < 0 || cellsX * size > kMaxSide || cellsY * size > kMaxSide)
        throw Error(ErrorKind::Usage, "size " + std::to_string(size) + ": a side of " +
                                          std::to_string(std::max(cellsX, cellsY) * size) +
                                          " texels; envmap makes images of 0 to " +
                                          std::to_string(kMaxSide) + " texels a side");
    LayoutSpec s;
    s.kind = kind;
    s.convention = c;
    s.arrangement = a;
    switch (kind) {
        case LayoutKind::LatLong:
            s.width = 2 * size, s.height = size;
            break;
        case LayoutKind::Cube: {
            int cx, cy;
            cubeCells(a, &cx, &cy);
            s.width = cx * size, s.height = cy * size;
            break;
        }
        case LayoutKind::Paraboloid:
            s.width = 2 * size, s.height = size;
            break;
        default:
            s.width = s.height = size;
            break;
    }
    return s;
}

int LayoutSpec::size() const {
    if (kind == LayoutKind::Cube) {
        int cx, cy;
        cubeCells(arrangement, &cx, &cy);
        return width / cx;
    }
    return height;
}

std::string LayoutSpec::describe() const {
    std::ostringstream os;
    os << layoutName(kind);
    if (kind == LayoutKind::Cube)
        os << " (" << arrangementName(arrangement) << ", " << size() << " px faces";
    else
        os << " (" << width << "x" << height;
    if (convention != Convention::GL) os << ", " << conventionName(convention) << " convention";
    os << ")";
    return os.str();
}

Convention defaultConvention(CubeArrangement a) {
    return a == CubeArrangement::OpenEXR ? Convention::OpenEXR : Convention::GL;
}

CubeArrangement defaultArrangement(Convention c) {
    return c == Convention::OpenEXR ? CubeArrangement::OpenEXR : CubeArrangement::HCross;
}

Mat3 LayoutSpec::conventionFrame() const {
    const Mat3 mirrorX = mirrorXMatrix(), identity;
    const bool exrCube = kind == LayoutKind::Cube && arrangement == CubeArrangement::OpenEXR;
    auto none = [&](const std::string& what) -> Error {
        return Error(ErrorKind::Usage, std::string("the ") + conventionName(convention) +
                                           " convention has no " + what);
    };
    if (exrCube && convention != Convention::OpenEXR && convention != Convention::LegacyGL &&
        convention != Convention::LegacyZUp)
        throw none("exr cube arrangement (that arrangement is the openexr convention's)");
    switch (convention) {
        case Convention::GL:
            // OpenGL's left-handed picture frame (see FRAME in the header).
            return kind == LayoutKind::LatLong || kind == LayoutKind::Cube ? mirrorX : identity;
        case Convention::FFmpeg:
            // v360 shares the OpenGL pictures; its "ball" is the mirror image of a real one.
            if (kind == LayoutKind::LatLong || kind == LayoutKind::Cube ||
                kind == LayoutKind::MirrorBall)
                return mirrorX;
            throw none(std::string(layoutName(kind)) +
                       " layout (its presets here: latlong, cube, mirrorball)");
        case Convention::OpenEXR:
            if (kind == LayoutKind::Cube && !exrCube)
                throw none(std::string(arrangementName(arrangement)) +
                           " arrangement (OpenEXR's cube is the exr arrangement)");
            return identity;
        case Convention::Blender:
            // Blender's Z-up world as glTF maps it, (x, y, z) -> (x, z, -y); its equirect is
            // then the gl picture turned by yaw 90, its Mirror Ball the envmap ball.
            if (kind == LayoutKind::LatLong) return Mat3::rotationY(0.5 * kPi) * mirrorX;
            if (kind == LayoutKind::MirrorBall) return identity;
            throw none(std::string(layoutName(kind)) +
                       " layout (Blender's: latlong as its equirect, mirrorball)");
        case Convention::HDRShop:
            if (kind == LayoutKind::Cube || kind == LayoutKind::Angular) return identity;
            throw none(std::string(layoutName(kind)) +
                       " layout (verified for HDR Shop: angular probes, cube crosses)");
        case Convention::ThreeJS:
            // Measured in three.js r187 in chromium (tests/engine/test_three.sh): a CubeTexture
            // is sampled at (-x, y, z) in OpenGL's face table (flipEnvMap), the gl cube;
            // an EquirectangularReflectionMapping texture at u = atan2(z, x) / 2pi + 1/2,
            // v = asin(y) / pi + 1/2 (v up), the gl picture turned by yaw 90, as Blender's.
            if (kind == LayoutKind::Cube) return mirrorX;
            if (kind == LayoutKind::LatLong) return Mat3::rotationY(0.5 * kPi) * mirrorX;
            throw none(std::string(layoutName(kind)) +
                       " layout (three.js': latlong as its equirect, cube as CubeTexture)");
        case Convention::LegacyGL:
        case Convention::LegacyZUp:
            return identity;
    }
    return identity;
}

Layout::Layout(const LayoutSpec& spec) : spec_(spec) {
    if (spec.width <= 0 || spec.height <= 0)
        throw Error(ErrorKind::Usage, std::string(layoutName(spec.kind)) + ": image size " +
                                          std::to_string(spec.width) + "x" +
                                          std::to_string(spec.height) + " is empty");
    toWorld_ = spec.orientation.matrix() * spec.conventionFrame();
    toLocal_ = toWorld_.transposed();
    const Mat3 mirrorX = mirrorXMatrix();
    bool isMirrorX = true;
    for (int i = 0; i < 3; ++i)
        for (int k = 0; k < 3; ++k) isMirrorX = isMirrorX && toWorld_.m[i][k] == mirrorX.m[i][k];
    frame_ = toWorld_.isIdentity() ? Frame::Identity : isMirrorX ? Frame::MirrorX : Frame::General;
}

bool Layout::direction(Vec2 p, Vec3* d) const {
    Vec3 local;
    if (!localDirection(p, &local)) return false;
    *d = toWorld(local);
    return true;
}

Vec2 Layout::position(Vec3 d) const {
    return localPosition(toLocal(d));
}

Jacobian Layout::jacobian(Vec2 p) const {
    Jacobian j = localJacobian(p);
    return {toWorld(j.dx), toWorld(j.dy)};
}

bool Layout::directionAndJacobian(Vec2 p, Vec3* d, Jacobian* j) const {
    if (!localDirectionAndJacobian(p, d, j)) return false;
    *d = toWorld(*d), *j = {toWorld(j->dx), toWorld(j->dy)};
    return true;
}

double Layout::tap(Vec2 q, int c, Vec3* d) const {
    const double w = localTap(q, c, d);
    if (w > 0) *d = toWorld(*d);
    return w;
}

Jacobian Layout::jacobianAt(Vec3 d) const {
    Jacobian j = localJacobianAt(toLocal(d));
    return {toWorld(j.dx), toWorld(j.dy)};
}

Vec3 Layout::extendedDirection(Vec2 p, int c) const {
    return toWorld(localExtended(p, c));
}

Jacobian Layout::localJacobian(Vec2 p) const {
    const double h = 1e-4;
    const int c = chart(p);
    Vec3 xp = localExtended({p.x + h, p.y}, c), xm = localExtended({p.x - h, p.y}, c);
    Vec3 yp = localExtended({p.x, p.y + h}, c), ym = localExtended({p.x, p.y - h}, c);
    return {(0.5 / h) * (xp - xm), (0.5 / h) * (yp - ym)};
}

double Layout::localAreaElement(Vec2 p) const {
    Jacobian j = localJacobian(p);
    return length(cross(j.dx, j.dy));
}

void Layout::rowSolidAngles(int j, double* out) const {
    for (int i = 0; i < width(); ++i) out[i] = texelSolidAngle(i, j);
}

bool Layout::blockInterior(int i0, int j0) const {
    if (i0 < 0 || j0 < 0 || i0 + 1 >= width() || j0 + 1 >= height()) return false;
    const Vec2 c0{i0 + 0.5, j0 + 0.5};
    const int ch = chart(c0);
    for (int dj = 0; dj < 2; ++dj)
        for (int di = 0; di < 2; ++di) {
            Vec2 c{i0 + di + 0.5, j0 + dj + 0.5};
            if (!localInside(c) || chart(c) != ch) return false;
        }
    return true;
}

bool Layout::texelPartial(int i, int j) const {
    for (int b = 0; b < 2; ++b)
        for (int a = 0; a < 2; ++a)
            if (!localInside({double(i + a), double(j + b)})) return true;
    return false;
}

std::unique_ptr<Layout> Layout::resized(int width, int height) const {
    LayoutSpec s = spec_;
    s.width = width;
    s.height = height;
    // Pyramid levels are centre-sampled: a 2x2 reduction of an edge-sampled image puts its
    // texel centres where the centre-sampled layout of half the size has them, to within
    // 1/(2(w-1)) of a level-0 texel.
    s.forceCentreSampled = true;
    return makeLayout(s);
}

int Layout::maxPyramidLevels() const {
    int k = 0;
    while (true) {
        int w = width() >> (k + 1), h = height() >> (k + 1);
        if (w < 1 || h < 1 || (w << (k + 1)) != width() || (h << (k + 1)) != height()) break;
        if (spec_.kind == LayoutKind::LatLong && (w < 2 || h < 1)) break;
        ++k;
    }
    return k;
}

double centreTexelAngle(const Layout& L) {
    return std::sqrt(L.areaElement(L.position({0, 0, 1})));
}

std::unique_ptr<Layout> makeLayout(const LayoutSpec& spec) {
    switch (spec.kind) {
        case LayoutKind::LatLong:
            return detail::makeLatLong(spec);
        case LayoutKind::Cube:
            return detail::makeCube(spec);
        case LayoutKind::Angular:
            return detail::makeAngular(spec);
        case LayoutKind::MirrorBall:
            return detail::makeMirrorBall(spec);
        case LayoutKind::Paraboloid:
            return detail::makeParaboloid(spec);
        case LayoutKind::Octahedral:
            return detail::makeOctahedral(spec);
        case LayoutKind::EqualAreaOctahedral:
            return detail::makeEqualAreaOctahedral(spec);
    }
    throw Error(ErrorKind::Usage, "unknown layout");
}

}  // namespace envmap
