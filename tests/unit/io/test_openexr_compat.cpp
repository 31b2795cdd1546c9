// The openexr lat-long and the exr cube arrangement must agree with libOpenEXR's own
// Imf::LatLongMap and Imf::CubeMap (ImfEnvmap.h) at many pixels. OpenEXR pixel positions
// are pixel indices (edge-sampled); envmap positions are continuous, centre at i + 0.5.
#include <OpenEXR/ImfEnvmap.h>
#include <envmap/core/layout.h>
#include <gtest/gtest.h>

#include <random>

#include "test_support.h"

using namespace envmap;

namespace {
Vec3 toVec(const Imath::V3f& v) {
    return normalize(Vec3{v.x, v.y, v.z});
}
}  // namespace

TEST(OpenEXRCompat, LatLongMatchesImfLatLongMap) {
    for (auto [w, h] :
         {std::pair{64, 32}, std::pair{1024, 512}, std::pair{1000, 500}, std::pair{6, 3}}) {
        LayoutSpec s;
        s.kind = LayoutKind::LatLong, s.width = w, s.height = h, s.convention = Convention::OpenEXR;
        auto L = makeLayout(s);
        Imath::Box2i dw({0, 0}, {w - 1, h - 1});
        std::mt19937 rng(1);
        std::uniform_real_distribution<float> ux(0, w - 1), uy(0, h - 1);
        for (int k = 0; k < 20000; ++k) {
            Imath::V2f pix(ux(rng), uy(rng));
            if (k < 4) pix = Imath::V2f(k % 2 ? w - 1 : 0, k / 2 ? h - 1 : 0);  // corners
            Vec3 ours;
            ASSERT_TRUE(L->direction({pix.x + 0.5, pix.y + 0.5}, &ours));
            const Vec3 theirs = toVec(Imf::LatLongMap::direction(dw, pix));
            ASSERT_LT(angleBetween(ours, theirs), 2e-6)
                << w << "x" << h << " at " << pix.x << "," << pix.y;
            // and back: our position of their direction is their pixel position + 0.5
            const Imath::V2f back =
                Imf::LatLongMap::pixelPosition(dw, Imath::V3f(theirs.x, theirs.y, theirs.z));
            const Vec2 p = L->position(theirs);
            if (std::abs(theirs.y) < 0.999) {  // longitude is arbitrary at the poles
                double dx = std::abs(p.x - (back.x + 0.5));
                dx = std::min(dx, std::abs(dx - (w - 1)));  // columns 0 and w-1 are one meridian
                ASSERT_LT(dx, 2e-3) << w << "x" << h;
            }
            ASSERT_NEAR(p.y, back.y + 0.5, 2e-3);
        }
    }
}

TEST(OpenEXRCompat, CubeMatchesImfCubeMap) {
    for (int n : {2, 16, 256, 63}) {
        auto L = makeLayout(LayoutSpec::withSize(LayoutKind::Cube, n, Convention::OpenEXR,
                                                 CubeArrangement::OpenEXR));
        Imath::Box2i dw({0, 0}, {n - 1, 6 * n - 1});
        ASSERT_EQ(Imf::CubeMap::sizeOfFace(dw), n);
        std::mt19937 rng(2);
        std::uniform_real_distribution<float> uf(0, n - 1);
        for (int f = 0; f < 6; ++f) {
            for (int k = 0; k < 5000; ++k) {
                Imath::V2f pif(uf(rng), uf(rng));
                if (k < 4) pif = Imath::V2f(k % 2 ? n - 1 : 0, k / 2 ? n - 1 : 0);
                const auto face = static_cast<Imf::CubeMapFace>(f);
                const Imath::V2f pix = Imf::CubeMap::pixelPosition(face, dw, pif);
                const Vec3 theirs = toVec(Imf::CubeMap::direction(face, dw, pif));
                Vec3 ours;
                ASSERT_TRUE(L->direction({pix.x + 0.5, pix.y + 0.5}, &ours)) << "face " << f;
                ASSERT_LT(angleBetween(ours, theirs), 2e-6)
                    << "n " << n << " face " << f << " pif " << pif.x << "," << pif.y;
            }
        }
        // direction -> pixel for random directions
        for (const Vec3& d : envmap::test::randomDirections(20000, 9)) {
            Imf::CubeMapFace face;
            Imath::V2f pif;
            Imf::CubeMap::faceAndPixelPosition(Imath::V3f(d.x, d.y, d.z), dw, face, pif);
            const Imath::V2f pix = Imf::CubeMap::pixelPosition(face, dw, pif);
            const Vec2 p = L->position(d);
            ASSERT_NEAR(p.x, pix.x + 0.5, 2e-3) << n;
            ASSERT_NEAR(p.y, pix.y + 0.5, 2e-3) << n;
        }
    }
}
