#include <envmap/core/error.h>
#include <envmap/frontend/convert_args.h>
#include <envmap/frontend/render_args.h>

namespace envmap {
namespace {

Vec3 parseVec3(const std::string& s, const std::string& option) {
    const auto v = parseNumberList(s, 3, 3, option, "x,y,z");
    return {v[0], v[1], v[2]};
}

// What render and to-perspective share: input, environment, filter, output.
RenderOptions commonOptions(const RenderArgs& a) {
    RenderOptions o;
    toFileOptions(a, &o);
    o.filter = parseOption<Filter>("--filter", a.filter, parseFilter, filterNames());
    parseImageSize(a.size, &o.camera.width, &o.camera.height, "--size");
    o.settings.threads = a.threads;
    return o;
}

}  // namespace

void parseImageSize(const std::string& s, int* w, int* h, const std::string& option) {
    const size_t x = s.find('x');
    auto number = [&](const std::string& part) {
        size_t used = 0;
        long v = 0;
        try {
            v = std::stol(part, &used);
        } catch (...) {
            used = 0;
        }
        if (used == 0 || used != part.size() || v <= 0 || v > 65536)
            throw Error(ErrorKind::Usage,
                        option + ": '" + s + "' is not a size (N or WxH, 1 to 65536)");
        return static_cast<int>(v);
    };
    *w = number(s.substr(0, x));
    *h = x == std::string::npos ? *w : number(s.substr(x + 1));
}

RenderOptions toRenderOptions(const RenderArgs& a) {
    RenderOptions o = commonOptions(a);
    o.object = parseOption<ObjectKind>("--object", a.object, parseObjectName, objectNames());
    if (!a.mesh.empty()) o.object = ObjectKind::Mesh;
    o.mesh = a.mesh;
    if (!a.mirrorPlane.empty() && a.mirrorFloor)
        throw Error(ErrorKind::Usage, "--mirror-plane and --mirror-floor exclude each other");
    if (!a.mirrorPlane.empty()) {
        const auto p = parseNumberList(a.mirrorPlane, 4, 4, "--mirror-plane", "a,b,c,d");
        o.mirrorPlane = std::array<double, 4>{p[0], p[1], p[2], p[3]};
    } else if (a.mirrorFloor) {
        // y = -1, under the unit-sized objects.
        o.mirrorPlane = std::array<double, 4>{0, 1, 0, 1};
    }
    o.camera.eye = parseVec3(a.eye, "--eye");
    o.camera.target = parseVec3(a.target, "--target");
    o.camera.up = parseVec3(a.up, "--up");
    o.camera.fovDeg = a.fov;
    o.settings.samplesPerAxis = a.samples;
    o.settings.maxBounces = a.bounces;
    o.settings.background = !a.noBackground;
    return o;
}

RenderOptions toPerspectiveOptions(const RenderArgs& a) {
    RenderOptions o = commonOptions(a);
    o.object = ObjectKind::None;
    Orientation view;
    view.yawDeg = a.yaw;
    view.pitchDeg = a.pitch;
    view.rollDeg = a.roll;
    o.camera = Camera::looking(view, a.fov, o.camera.width, o.camera.height);
    o.settings.samplesPerAxis = 1;
    o.toneMap = o.toneMap.value_or(ToneMap::None);
    return o;
}

}  // namespace envmap
