// Previews against closed forms: the distant sphere is the mirror-ball layout, a planar
// mirror is the view of the mirrored camera, a cube face seen face-on is the planar
// reflection formula, the pinhole view is the planar map; antialiasing by coverage,
// filtering of a distant sphere, meshes, the torus, tone curves.
#include <envmap/analysis/environment.h>
#include <envmap/core/error.h>
#include <envmap/core/lookup.h>
#include <envmap/core/resample.h>
#include <envmap/render/camera.h>
#include <envmap/render/render.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>

using namespace envmap;

namespace {

// A smooth positive environment with distinct channels (no symmetry hides a flip).
void smoothValue(Vec3 d, float* o) {
    o[0] = float(1 + 0.5 * d.x + 0.3 * d.y * d.y - 0.2 * d.z + 0.4 * d.x * d.z);
    o[1] = float(1 - 0.4 * d.x + 0.5 * d.y);
    o[2] = float(1.2 + 0.6 * d.z - 0.3 * d.x * d.y);
}

struct Env {
    std::unique_ptr<Layout> layout;
    Image image;
    std::unique_ptr<EnvironmentLookup> lookup;
};

Env makeEnv(const std::function<void(Vec3, float*)>& f, int size = 256) {
    Env e;
    e.layout = makeLayout(LayoutSpec::withSize(LayoutKind::LatLong, size));
    Environment env;
    env.smooth = f;
    e.image = rasterize(env, *e.layout, 3);
    e.lookup = std::make_unique<EnvironmentLookup>(e.image, *e.layout);
    return e;
}

// 0 and 2 (mean 1) in cells of pi/n in longitude and latitude.
std::function<void(Vec3, float*)> checkerboard(int n) {
    return [n](Vec3 d, float* o) {
        const double lon = std::atan2(d.x, d.z), lat = std::asin(std::clamp(d.y, -1.0, 1.0));
        const int k = int(std::floor(lon / (kPi / n))) + int(std::floor(lat / (kPi / n)));
        o[0] = o[1] = o[2] = (k & 1) ? 2.0f : 0.0f;
    };
}

double degrees(double rad) {
    return rad * 180 / kPi;
}

struct Stats {
    double rms = 0, max = 0;
    int count = 0;
};

// Relative differences |a - b| / |b| over the pixels where `use(i, j)`.
template <class Use, class Ref>
Stats compare(const Image& a, const Use& use, const Ref& ref) {
    Stats s;
    double sum = 0;
    for (int j = 0; j < a.height; ++j)
        for (int i = 0; i < a.width; ++i) {
            if (!use(i, j)) continue;
            float r[3];
            ref(i, j, r);
            for (int c = 0; c < 3; ++c) {
                const double e = std::abs(a.at(i, j)[c] - r[c]) / std::abs(r[c]);
                sum += e * e;
                s.max = std::max(s.max, e);
                ++s.count;
            }
        }
    s.rms = s.count ? std::sqrt(sum / s.count) : HUGE_VAL;
    return s;
}

}  // namespace

// The image of a mirror sphere seen from far along -Z is the mirror-ball layout (OpenGL
// sphere map): render against to-mirrorball of the same environment, and both against the
// analytic value along R = 2 N (N.V) - V.
TEST(Render, DistantSphereIsTheMirrorBall) {
    const Env e = makeEnv(smoothValue);
    const int n = 128;
    Camera cam;
    cam.eye = {0, 0, 1e6};
    cam.target = {0, 0, 0};
    cam.up = {0, 1, 0};
    cam.fovDeg = 2 * degrees(std::atan(1e-6));  // the origin plane spans [-1, 1]
    cam.width = cam.height = n;
    Scene scene;
    scene.shapes.push_back(makeSphere({0, 0, 0}, 1));
    RenderSettings st;
    const Image render = renderScene(scene, cam, *e.lookup, st);

    auto ball = makeLayout(LayoutSpec::withSize(LayoutKind::MirrorBall, n));
    const Image mb = resample(e.image, *e.layout, *ball).image;
    // Texels wholly inside r < 0.9 (the rim's texels are partial in the layout).
    auto inside = [&](int i, int j) {
        const double a = 2 * (i + 0.5) / n - 1, b = 1 - 2 * (j + 0.5) / n;
        return std::hypot(a, b) < 0.9;
    };
    const Stats vsLayout = compare(render, inside, [&](int i, int j, float* r) {
        for (int c = 0; c < 3; ++c) r[c] = mb.at(i, j)[c];
    });
    const Stats vsAnalytic = compare(render, inside, [&](int i, int j, float* r) {
        const double a = 2 * (i + 0.5) / n - 1, b = 1 - 2 * (j + 0.5) / n;
        const Vec3 nrm{a, b, std::sqrt(1 - a * a - b * b)};
        const Vec3 v{0, 0, 1};
        smoothValue(2 * dot(nrm, v) * nrm - v, r);
    });
    std::printf(
        "render vs to-mirrorball: rel RMS %.2e, max %.2e over %d values; vs analytic "
        "R: RMS %.2e, max %.2e\n",
        vsLayout.rms, vsLayout.max, vsLayout.count, vsAnalytic.rms, vsAnalytic.max);
    EXPECT_GT(vsLayout.count, 3 * 9000);
    // Measured 5.5e-5 / 4.1e-4 and 9.8e-5 / 5.7e-4 (the texel mean against the centre value).
    EXPECT_LT(vsLayout.rms, 5e-4);
    EXPECT_LT(vsLayout.max, 3e-3);
    EXPECT_LT(vsAnalytic.rms, 5e-4);
    EXPECT_LT(vsAnalytic.max, 3e-3);
}

// A planar mirror shows the environment as seen by the camera mirrored in the plane
// (whose image is left-right reversed): render with the mirror against the mirrored
// camera's view of the bare environment, pixel for pixel.
TEST(Render, MirrorPlaneIsTheMirroredCamerasView) {
    const Env e = makeEnv(smoothValue);
    const Vec3 n = normalize({0.2, 1, -0.1});
    const double d = 0.3;  // plane n.p + d = 0
    auto mirror = [&](Vec3 p, bool point) { return p - 2 * (dot(n, p) + (point ? d : 0)) * n; };
    Camera cam;
    cam.eye = {0.1, 1.2, 0.4};
    cam.target = {0.4, -0.5, -2};
    cam.up = {0, 1, 0};
    cam.fovDeg = 80;
    cam.width = 96;
    cam.height = 64;
    Scene scene;
    scene.shapes.push_back(makePlane(n, d));
    RenderSettings st;
    st.samplesPerAxis = 1;
    st.background = false;
    const Image seen = renderScene(scene, cam, *e.lookup, st);

    Camera mc = cam;
    mc.eye = mirror(cam.eye, true);
    mc.target = mirror(cam.target, true);
    mc.up = mirror(cam.up, false);
    const Image view = renderScene(Scene{}, mc, *e.lookup, RenderSettings{1, true, 8, 0, {}});
    int hits = 0;
    const Stats s = compare(
        seen,
        [&](int i, int j) {
            const bool h = seen.at(i, j)[3] == 1.0f;
            hits += h;
            return h;
        },
        [&](int i, int j, float* r) {
            for (int c = 0; c < 3; ++c) r[c] = view.at(view.width - 1 - i, j)[c];
        });
    std::printf("mirror plane vs mirrored camera: %d pixels, rel RMS %.2e, max %.2e\n", hits, s.rms,
                s.max);
    EXPECT_GT(hits, 96 * 64 / 3);
    EXPECT_LT(hits, 96 * 64);  // the horizon is in view: the test sees both cases
    EXPECT_LT(s.max, 1e-5);
}

// A cube face seen face-on is a planar mirror: the pixel's ray D reflects to
// (Dx, Dy, -Dz) (the seed's planar reflection).
TEST(Render, CubeFaceOnIsThePlanarFormula) {
    const Env e = makeEnv(smoothValue);
    Camera cam;
    cam.eye = {0, 0, 10};
    cam.target = {0, 0, 0};
    cam.fovDeg = 2 * degrees(std::atan(0.75 / 9.2));  // inside the +Z face (z = 0.8)
    cam.width = cam.height = 64;
    Scene scene;
    scene.shapes.push_back(makeCube({0, 0, 0}, 0.8));
    RenderSettings st;
    st.background = false;
    const Image img = renderScene(scene, cam, *e.lookup, st);
    const Stats s = compare(
        img, [&](int i, int j) { return img.at(i, j)[3] == 1.0f; },
        [&](int i, int j, float* r) {
            const Vec3 dd = cam.ray(i + 0.5, j + 0.5).d;
            smoothValue({dd.x, dd.y, -dd.z}, r);
        });
    std::printf("cube face vs planar formula: %d values, rel RMS %.2e, max %.2e\n", s.count, s.rms,
                s.max);
    EXPECT_EQ(s.count, 3 * 64 * 64);
    EXPECT_LT(s.rms, 2e-4);  // measured 1.6e-5, max 4.1e-5
    EXPECT_LT(s.max, 5e-4);
}

// The pinhole view along -Z with a 90-degree field is the planar map
// s = Vx / -Vz * 0.5 + 0.5, t = Vy / Vz * 0.5 + 0.5.
TEST(Render, PerspectiveViewIsThePlanarMap) {
    const Env e = makeEnv(smoothValue);
    const int w = 64;
    const Camera cam = Camera::looking({}, 90, w, w);
    const Image img = renderScene(Scene{}, cam, *e.lookup, RenderSettings{1, true, 8, 0, {}});
    const Stats s = compare(
        img, [](int, int) { return true; },
        [&](int i, int j, float* r) {
            const double sx = (i + 0.5) / w, ty = (j + 0.5) / w;
            smoothValue(normalize({2 * sx - 1, 1 - 2 * ty, -1}), r);
        });
    std::printf("perspective vs planar map: rel RMS %.2e, max %.2e\n", s.rms, s.max);
    EXPECT_LT(s.rms, 2e-4);  // measured 3.5e-5, max 1.1e-4
    EXPECT_LT(s.max, 1e-3);
    // The named directions of Camera::looking.
    auto centre = [](double yaw, double pitch) {
        Orientation o;
        o.yawDeg = yaw, o.pitchDeg = pitch;
        return Camera::looking(o, 90, 2, 2).ray(1, 1).d;
    };
    const Vec3 c180 = centre(180, 0), c90 = centre(90, 0), up = centre(0, 90);
    EXPECT_NEAR(c180.z, 1, 1e-12);
    EXPECT_NEAR(c90.x, -1, 1e-12);
    EXPECT_NEAR(up.y, 1, 1e-12);
}

// Coverage antialiasing: with --no-bg the alpha of a sphere sums to the area of its
// projected disc (s^2 rays per pixel: the error is a fraction of the rim's pixels / s^2).
TEST(Render, SilhouetteCoverageIsTheDiscArea) {
    const Env e = makeEnv(smoothValue, 64);
    Camera cam;
    cam.eye = {0, 0, 10};
    cam.target = {0.013, -0.007, 0};  // off the pixel grid
    cam.fovDeg = 20;
    cam.width = cam.height = 128;
    Scene scene;
    scene.shapes.push_back(makeSphere({0, 0, 0}, 1));
    RenderSettings st;
    st.background = false;
    st.samplesPerAxis = 4;
    const Image img = renderScene(scene, cam, *e.lookup, st);
    double sum = 0;
    int partial = 0;
    for (int j = 0; j < img.height; ++j)
        for (int i = 0; i < img.width; ++i) {
            const float a = img.at(i, j)[3];
            ASSERT_GE(a, 0.0f);
            ASSERT_LE(a, 1.0f);
            sum += a;
            partial += a > 0 && a < 1;
        }
    // The silhouette cone has half-angle asin(1/10): on the image plane (distance 1) an
    // ellipse about the nearly centred axis; a disc of radius tan(asin 0.1) to first order.
    const double pix = 2 * std::tan(10 * kPi / 180) / 128;
    const double rho = std::tan(std::asin(0.1)) / pix;
    const double area = kPi * rho * rho;
    std::printf("coverage %.2f px^2 vs disc %.2f px^2 (%d partial pixels)\n", sum, area, partial);
    EXPECT_NEAR(sum / area, 1.0, 3e-3);
    EXPECT_GT(partial, 100);
}

// A small distant sphere reflects the whole sphere of directions in a few pixels: the
// ray-differential footprint averages a fine checkerboard, point sampling aliases.
TEST(Render, DistantSphereDoesNotAlias) {
    const Env e = makeEnv(checkerboard(64), 256);
    Camera cam;
    cam.eye = {0, 0, 40};
    cam.fovDeg = 4;
    cam.width = cam.height = 32;
    Scene scene;
    scene.shapes.push_back(makeSphere({0, 0, 0}, 1));
    RenderSettings st;
    st.samplesPerAxis = 1;
    st.background = false;
    auto spread = [&](Filter f) {
        const EnvironmentLookup lk(e.image, *e.layout, f);
        const Image img = renderScene(scene, cam, lk, st);
        double s = 0, s2 = 0;
        int n = 0;
        for (int j = 0; j < img.height; ++j)
            for (int i = 0; i < img.width; ++i)
                if (img.at(i, j)[3] == 1.0f) {
                    const double v = img.at(i, j)[0];
                    s += v, s2 += v * v, ++n;
                }
        const double mean = s / n;
        return std::make_pair(mean, std::sqrt(std::max(0.0, s2 / n - mean * mean)));
    };
    const auto [areaMean, areaStd] = spread(Filter::Area);
    const auto [pointMean, pointStd] = spread(Filter::Bilinear);
    std::printf(
        "distant sphere over a checkerboard of mean 1: area filter mean %.3f std %.3f; "
        "bilinear point sampling mean %.3f std %.3f\n",
        areaMean, areaStd, pointMean, pointStd);
    EXPECT_NEAR(areaMean, 1.0, 0.1);
    EXPECT_LT(areaStd, 0.15);
    EXPECT_GT(pointStd, 0.5);
}

// The footprint from the ray differentials is the pixel's: one filtered ray per pixel
// matches the mean of 16 x 16 point-sampled rays over the pixel (the box the area filter
// stands for) on a sphere whose reflection minifies a checkerboard several times.
TEST(Render, RayDifferentialFootprintIsThePixel) {
    const Env e = makeEnv(checkerboard(48), 512);
    Camera cam;
    cam.eye = {0, 0, 6};
    cam.fovDeg = 22;
    cam.width = cam.height = 48;
    Scene scene;
    scene.shapes.push_back(makeSphere({0, 0, 0}, 1));
    RenderSettings one, many;
    one.samplesPerAxis = 1;
    one.background = many.background = false;
    many.samplesPerAxis = 16;
    const Image filtered = renderScene(scene, cam, *e.lookup, one);
    const EnvironmentLookup point(e.image, *e.layout, Filter::Bilinear);
    const Image reference = renderScene(scene, cam, point, many);
    const Image aliased = renderScene(scene, cam, point, one);
    auto rms = [&](const Image& a) {
        double s = 0;
        int n = 0;
        for (int j = 0; j < cam.height; ++j)
            for (int i = 0; i < cam.width; ++i) {
                // pixels wholly on the sphere, away from its rim (r < 0.9 of the disc)
                if (filtered.at(i, j)[3] < 1 || reference.at(i, j)[3] < 1) continue;
                const Vec3 d = cam.ray(i + 0.5, j + 0.5).d;
                if (std::hypot(d.x, d.y) > 0.9 * std::tan(std::asin(1.0 / 6))) continue;
                const double e1 = a.at(i, j)[0] - reference.at(i, j)[0];
                s += e1 * e1, ++n;
            }
        return std::sqrt(s / n);
    };
    const double f = rms(filtered), p = rms(aliased);
    std::printf(
        "one filtered ray vs 256 point samples per pixel: RMS %.3f (checker 0/2); one "
        "point sample: %.3f\n",
        f, p);
    // Measured 0.039. With the differentials doubled the same comparison gives 0.081 (too
    // blurred), halved 0.336 (aliased): the bound tells a factor of 2 either way.
    EXPECT_LT(f, 0.06);
    EXPECT_GT(p, 10 * f);
}

// A tessellated sphere (an OBJ without normals: smooth normals are computed) renders like
// the analytic sphere.
TEST(Render, ObjMeshWithComputedNormalsMatchesTheSphere) {
    const std::string path = ::testing::TempDir() + "envmap_uvsphere.obj";
    {
        std::ofstream f(path);
        const int nu = 96, nv = 48;
        f << "# uv sphere\n";
        f << "v 0 1 0\nv 0 -1 0\n";
        for (int j = 1; j < nv; ++j)
            for (int i = 0; i < nu; ++i) {
                const double th = kPi * j / nv, ph = 2 * kPi * i / nu;
                f << "v " << std::sin(th) * std::sin(ph) << " " << std::cos(th) << " "
                  << std::sin(th) * std::cos(ph) << "\n";
            }
        auto idx = [&](int j, int i) { return 3 + (j - 1) * nu + (i % nu); };
        for (int i = 0; i < nu; ++i) f << "f 1 " << idx(1, i) << " " << idx(1, i + 1) << "\n";
        for (int j = 1; j + 1 < nv; ++j)
            for (int i = 0; i < nu; ++i)  // quads: triangulated by the reader
                f << "f " << idx(j, i) << " " << idx(j + 1, i) << " " << idx(j + 1, i + 1) << " "
                  << idx(j, i + 1) << "\n";
        for (int i = 0; i < nu; ++i)
            f << "f 2 " << idx(nv - 1, i + 1) << " " << idx(nv - 1, i) << "\n";
    }
    TriangleMesh m = readObj(path);
    EXPECT_EQ(m.positions.size(), size_t(2 + 96 * 47));
    EXPECT_EQ(m.indices.size(), size_t(3 * (2 * 96 + 2 * 96 * 46)));
    for (size_t k = 0; k < m.positions.size(); ++k)  // smooth normals of a sphere: radial
        ASSERT_GT(dot(m.normals[k], m.positions[k]), 0.999);
    fitMesh(m);
    const Env e = makeEnv(smoothValue);
    Camera cam;
    cam.eye = {0.3, 0.8, 4};
    cam.fovDeg = 35;
    cam.width = cam.height = 96;
    RenderSettings st;
    st.background = false;
    Scene mesh, sphere;
    mesh.shapes.push_back(makeMesh(std::move(m)));
    sphere.shapes.push_back(makeSphere({0, 0, 0}, 1));
    const Image a = renderScene(mesh, cam, *e.lookup, st);
    const Image b = renderScene(sphere, cam, *e.lookup, st);
    const Stats s = compare(
        a, [&](int i, int j) { return a.at(i, j)[3] == 1.0f && b.at(i, j)[3] == 1.0f; },
        [&](int i, int j, float* r) {
            for (int c = 0; c < 3; ++c) r[c] = b.at(i, j)[c];
        });
    std::printf("OBJ sphere (96x48) vs analytic sphere: %d values, rel RMS %.2e, max %.2e\n",
                s.count, s.rms, s.max);
    EXPECT_GT(s.count, 3 * 2000);
    EXPECT_LT(s.rms, 5e-3);
    std::remove(path.c_str());
}

TEST(Render, ObjErrorsNameTheFile) {
    const std::string path = ::testing::TempDir() + "envmap_bad.obj";
    {
        std::ofstream f(path);
        f << "v 0 0 0\nv 1 0 0\nf 1 2 7\n";
    }
    try {
        readObj(path);
        FAIL() << "a face with a missing vertex was accepted";
    } catch (const Error& err) {
        EXPECT_NE(std::string(err.what()).find(path), std::string::npos) << err.what();
    }
    EXPECT_THROW(readObj(path + ".absent"), Error);
    std::remove(path.c_str());
}

// Ray-torus hits against the torus's geometry (R = 1, r = 0.4 about +Y).
TEST(Render, TorusHits) {
    auto torus = makeTorus({0, 0, 0}, 1, 0.4);
    Hit h;
    ASSERT_TRUE(torus->intersect({1, 5, 0}, {0, -1, 0}, 0, HUGE_VAL, &h));
    EXPECT_NEAR(h.t, 4.6, 1e-9);
    EXPECT_NEAR(h.n.y, 1, 1e-9);
    EXPECT_FALSE(torus->intersect({0, 5, 0}, {0, -1, 0}, 0, HUGE_VAL, &h));  // the hole
    ASSERT_TRUE(torus->intersect({5, 0, 0}, {-1, 0, 0}, 0, HUGE_VAL, &h));
    EXPECT_NEAR(h.t, 3.6, 1e-9);
    EXPECT_NEAR(h.n.x, 1, 1e-9);
    // The inner wall from inside the hole.
    ASSERT_TRUE(torus->intersect({0, 0, 0}, {0, 0, 1}, 0, HUGE_VAL, &h));
    EXPECT_NEAR(h.t, 0.6, 1e-9);
    EXPECT_NEAR(h.n.z, -1, 1e-9);
    // A grazing ray over the top (y = 0.4 exactly touches at x = +-1).
    const Vec3 dir = normalize({1, 0, 0.001});
    EXPECT_TRUE(torus->intersect({-3, 0.3999, 0}, dir, 0, HUGE_VAL, &h));
    EXPECT_FALSE(torus->intersect({-3, 0.4001, 0}, dir, 0, HUGE_VAL, &h));
}
