// The mip-map path (resample/mipmap_path.h): its interpolated map against the exact map.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>

#include "core/resample/brute_force.h"
#include "core/resample/resample_cases.h"

using namespace envmap;
using namespace envmap::resample_test;
using resampling::Path;

class MipMapInterpolatedMap : public EverySource {};

TEST_P(MipMapInterpolatedMap, AgreesWithTheExactMap) {
    // The fast and bilinear filters interpolate the map output -> source over cells where
    // its measured error is under a twentieth of a texel; exactMap evaluates every tap. On
    // smooth inputs the two must agree far inside the accuracy the tests above ask for,
    // for every pair, including the singular rims of the circular layouts.
    Environment env = vmfEnv();
    for (Filter f : {Filter::Fast, Filter::Bilinear}) {
        double worst = 0;
        std::string worstPair;
        {
            const LayoutSpec ss = source();
            auto from = makeLayout(ss);
            Image src = rasterize(env, *from, 2);
            for (const LayoutSpec& ds : comparableSpecs()) {
                auto to = makeLayout(ds);
                ResampleOptions fitted, exact;
                fitted.filter = exact.filter = f;
                exact.exactMap = true;
                const ResampleResult a = along(Path::MipMap, src, *from, *to, fitted),
                                     b = along(Path::MipMap, src, *from, *to, exact);
                const double e = relRmse(a.image, b.image, *to);
                EXPECT_LT(e, 2e-3)
                    << filterName(f) << ": " << ss.describe() << " -> " << ds.describe();
                if (e > worst) worst = e, worstPair = ss.describe() + " -> " + ds.describe();
            }
        }
        std::printf("[resample] %s, interpolated vs exact map: worst rel. RMSE %.2e (%s)\n",
                    filterName(f), worst, worstPair.c_str());
    }
}
ENVMAP_FOR_EVERY_SOURCE(MipMapInterpolatedMap);
