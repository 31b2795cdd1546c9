#include <envmap/error.h>
#include <envmap/layout.h>

#include <algorithm>
#include <cmath>
#include <sstream>

#include "layouts/factories.h"

namespace envmap {
namespace {

struct NameEntry {
    LayoutKind kind;
    const char* name;
};
constexpr NameEntry kLayoutNames[] = {
    {LayoutKind::LatLong, "latlong"},
    {LayoutKind::Cube, "cube"},
    {LayoutKind::Angular, "angular"},
    {LayoutKind::MirrorBall, "mirrorball"},
    {LayoutKind::Paraboloid, "paraboloid"},
    {LayoutKind::Octahedral, "octahedral"},
    {LayoutKind::EqualAreaOctahedral, "octahedral-equal-area"},
};

}  // namespace

const char* layoutName(LayoutKind kind) {
    for (const auto& e : kLayoutNames)
        if (e.kind == kind) return e.name;
    return "?";
}

std::optional<LayoutKind> parseLayoutName(const std::string& name) {
    for (const auto& e : kLayoutNames)
        if (name == e.name) return e.kind;
    return std::nullopt;
}

const std::vector<LayoutKind>& allLayoutKinds() {
    static const std::vector<LayoutKind> all = [] {
        std::vector<LayoutKind> v;
        for (const auto& e : kLayoutNames) v.push_back(e.kind);
        return v;
    }();
    return all;
}

const char* conventionName(Convention c) {
    switch (c) {
        case Convention::GL:
            return "gl";
        case Convention::OpenEXR:
            return "openexr";
        case Convention::ZUp:
            return "zup";
    }
    return "?";
}

std::optional<Convention> parseConvention(const std::string& name) {
    if (name == "gl" || name == "opengl") return Convention::GL;
    if (name == "openexr" || name == "exr" || name == "oiio") return Convention::OpenEXR;
    if (name == "zup" || name == "z-up") return Convention::ZUp;
    return std::nullopt;
}

const char* arrangementName(CubeArrangement a) {
    switch (a) {
        case CubeArrangement::HCross:
            return "hcross";
        case CubeArrangement::VCross:
            return "vcross";
        case CubeArrangement::HStrip:
            return "hstrip";
        case CubeArrangement::VStrip:
            return "vstrip";
        case CubeArrangement::Grid3x2:
            return "3x2";
        case CubeArrangement::OpenEXR:
            return "exr";
    }
    return "?";
}

std::optional<CubeArrangement> parseArrangement(const std::string& name) {
    for (auto a : {CubeArrangement::HCross, CubeArrangement::VCross, CubeArrangement::HStrip,
                   CubeArrangement::VStrip, CubeArrangement::Grid3x2, CubeArrangement::OpenEXR})
        if (name == arrangementName(a)) return a;
    return std::nullopt;
}

Mat3 Orientation::matrix() const {
    const double d2r = kPi / 180.0;
    Mat3 r = Mat3::rotationY(yawDeg * d2r) * Mat3::rotationX(pitchDeg * d2r) *
             Mat3::rotationZ(rollDeg * d2r);
    if (flip) {
        Mat3 f;
        f.m[0][0] = -1;
        r = r * f;
    }
    return r;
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

Layout::Layout(const LayoutSpec& spec) : spec_(spec) {
    if (spec.width <= 0 || spec.height <= 0)
        throw Error(ErrorKind::Usage, std::string(layoutName(spec.kind)) + ": image size " +
                                          std::to_string(spec.width) + "x" +
                                          std::to_string(spec.height) + " is empty");
    toWorld_ = spec.orientation.matrix();
    toLocal_ = toWorld_.transposed();
    identityFrame_ = toWorld_.isIdentity();
}

bool Layout::direction(Vec2 p, Vec3* d) const {
    Vec3 local;
    if (!localDirection(p, &local)) return false;
    *d = identityFrame_ ? local : toWorld_ * local;
    return true;
}

Vec2 Layout::position(Vec3 d) const {
    return localPosition(identityFrame_ ? d : toLocal_ * d);
}

Jacobian Layout::jacobian(Vec2 p) const {
    Jacobian j = localJacobian(p);
    if (!identityFrame_) j = {toWorld_ * j.dx, toWorld_ * j.dy};
    return j;
}

bool Layout::directionAndJacobian(Vec2 p, Vec3* d, Jacobian* j) const {
    if (!localDirectionAndJacobian(p, d, j)) return false;
    if (!identityFrame_) *d = toWorld_ * *d, *j = {toWorld_ * j->dx, toWorld_ * j->dy};
    return true;
}

double Layout::tap(Vec2 q, int c, Vec3* d) const {
    const double w = localTap(q, c, d);
    if (w > 0 && !identityFrame_) *d = toWorld_ * *d;
    return w;
}

Jacobian Layout::jacobianAt(Vec3 d) const {
    if (identityFrame_) return localJacobianAt(d);
    Jacobian j = localJacobianAt(toLocal_ * d);
    return {toWorld_ * j.dx, toWorld_ * j.dy};
}

Vec3 Layout::extendedDirection(Vec2 p, int c) const {
    Vec3 local = localExtended(p, c);
    return identityFrame_ ? local : toWorld_ * local;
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
