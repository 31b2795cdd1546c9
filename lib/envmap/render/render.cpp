#include <envmap/core/detail/name_table.h>
#include <envmap/core/error.h>
#include <envmap/core/parallel.h>
#include <envmap/render/render.h>

#include <atomic>
#include <cmath>
#include <vector>

namespace envmap {

namespace {
constexpr Named<ObjectKind> kObjects[] = {{ObjectKind::None, "none"},
                                          {ObjectKind::Sphere, "sphere"},
                                          {ObjectKind::Torus, "torus"},
                                          {ObjectKind::Cube, "cube"},
                                          {ObjectKind::Mesh, "mesh"}};
}  // namespace

const char* objectName(ObjectKind k) {
    return nameIn(kObjects, k);
}
std::optional<ObjectKind> parseObjectName(const std::string& name) {
    return parseIn(kObjects, name);
}
std::vector<std::string> objectNames() {
    return namesIn(kObjects);
}

Scene makePreviewScene(ObjectKind object, const std::string& meshPath,
                       const std::optional<std::array<double, 4>>& plane, size_t maxBytes) {
    Scene s;
    switch (object) {
        case ObjectKind::None:
            break;
        case ObjectKind::Sphere:
            s.shapes.push_back(makeSphere({0, 0, 0}, 1));
            break;
        case ObjectKind::Torus:
            s.shapes.push_back(makeTorus({0, 0, 0}, 1, 0.4));
            break;
        case ObjectKind::Cube:
            s.shapes.push_back(makeCube({0, 0, 0}, 0.8));
            break;
        case ObjectKind::Mesh: {
            if (meshPath.empty())
                throw Error(ErrorKind::Usage, "a mesh object needs a mesh file (OBJ)");
            TriangleMesh m = readObj(meshPath, maxBytes);
            fitMesh(m);
            s.shapes.push_back(makeMesh(std::move(m)));
            break;
        }
    }
    if (plane) {
        const auto& p = *plane;
        s.shapes.push_back(makePlane({p[0], p[1], p[2]}, p[3]));
    }
    return s;
}

namespace {

// Follows one ray through its mirror bounces, carrying its differentials (Igehy 1999:
// transfer eq. 10-11, reflection eq. 14-15), and reads the environment where it leaves.
// Returns false when the primary ray hits nothing (background).
bool trace(const Scene& scene, const EnvironmentLookup& env, Ray r, int maxBounces, float* out) {
    bool hitAny = false;
    for (int bounce = 0; bounce < maxBounces; ++bounce) {
        Hit h;
        const Shape* shape = nullptr;
        // Secondary rays start on a surface: a relative epsilon keeps them off it.
        const double tmin = bounce == 0 ? 0.0 : 1e-9 * (1 + length(r.o));
        if (!scene.intersect(r.o, r.d, tmin, HUGE_VAL, &h, &shape)) break;
        hitAny = true;
        Vec3 n = h.n;
        double sign = 1;
        if (dot(r.d, n) > 0) n = -n, sign = -1;  // mirrors on both sides
        const double dn = dot(r.d, n);
        // Transfer to the hit point: dP = dO + t dD, moved along D back onto the surface.
        auto transfer = [&](Vec3 dO, Vec3 dD) {
            const Vec3 dp = dO + h.t * dD;
            return dp - (dot(dp, n) / dn) * r.d;
        };
        const Vec3 dpx = transfer(r.dodx, r.dddx), dpy = transfer(r.dody, r.dddy);
        const Vec3 dnx = sign * shape->normalDerivative(h, dpx);
        const Vec3 dny = sign * shape->normalDerivative(h, dpy);
        auto reflectDiff = [&](Vec3 dD, Vec3 dN) {
            return dD - 2 * (dn * dN + (dot(dD, n) + dot(r.d, dN)) * n);
        };
        Ray next;
        // Off the surface on the reflected side, by more than the hit's rounding error.
        next.o = h.p + 1e-9 * (1 + length(h.p)) * n;
        next.d = normalize(r.d - 2 * dn * n);
        next.dodx = dpx;
        next.dody = dpy;
        next.dddx = reflectDiff(r.dddx, dnx);
        next.dddy = reflectDiff(r.dddy, dny);
        r = next;
    }
    env.sample(r.d, r.dddx, r.dddy, out);
    return hitAny;
}

}  // namespace

Image renderScene(const Scene& scene, const Camera& cam, const EnvironmentLookup& env,
                  const RenderSettings& st) {
    cam.validate();
    if (st.samplesPerAxis < 1 || st.samplesPerAxis > 16)
        throw Error(ErrorKind::Usage, "samples per axis must be between 1 and 16");
    const int nc = env.channels();
    const bool alpha = !st.background;
    const int outc = alpha ? 4 : 3;
    Image img(cam.width, cam.height, outc,
              alpha ? std::vector<std::string>{"R", "G", "B", "A"}
                    : std::vector<std::string>{"R", "G", "B"});
    const int s = st.samplesPerAxis;
    const double inv = 1.0 / s, weight = 1.0 / (s * s);
    std::atomic<int> rowsDone{0};
    parallelFor(cam.height, st.threads, [&](int j) {
        std::vector<float> v(nc);
        for (int i = 0; i < cam.width; ++i) {
            double acc[3] = {0, 0, 0}, cover = 0;
            for (int b = 0; b < s; ++b)
                for (int a = 0; a < s; ++a) {
                    Ray r = cam.ray(i + (a + 0.5) * inv, j + (b + 0.5) * inv);
                    // Each ray stands for 1/s of the pixel along each axis.
                    r.dddx = inv * r.dddx, r.dddy = inv * r.dddy;
                    r.dodx = inv * r.dodx, r.dody = inv * r.dody;
                    const bool hit = trace(scene, env, r, st.maxBounces, v.data());
                    if (alpha && !hit) continue;
                    for (int k = 0; k < 3; ++k) acc[k] += v[nc >= 3 ? k : 0];
                    cover += 1;
                }
            float* o = img.at(i, j);
            for (int k = 0; k < 3; ++k) o[k] = static_cast<float>(acc[k] * weight);
            if (alpha) o[3] = static_cast<float>(cover * weight);
        }
        const int done = ++rowsDone;
        if (st.progress) st.progress(static_cast<double>(done) / cam.height);
    });
    return img;
}

}  // namespace envmap
