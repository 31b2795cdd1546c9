#!/usr/bin/env bash
# The whole test suite under AddressSanitizer + UndefinedBehaviorSanitizer, in build-asan/.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
"$root/scripts/install-deps.sh" --tests
build="$root/build-asan"
# shellcheck source=scripts/generator.sh
source "$root/scripts/generator.sh"
# -O1 -g1, as the AddressSanitizer manual advises (-O1 for speed with accurate reports; -g1:
# line tables for the reports' stacks, without the full debug information that made the
# build of some 40 test programs and their links take 17 minutes on the 2-core machine).
cmake -S "$root" -B "$build" $(cmake_generator "$build") -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1 -DNDEBUG" -DENVMAP_SANITIZE=ON \
    -DENVMAP_BUILD_BENCH=OFF >/dev/null
cmake --build "$build" -j "$(nproc)"
cd "$build"
# The resampler's every-pair sweeps (test_resample, one test per source layout) run here for
# seven of their ten sources. The sanitizers check memory and undefined behaviour, which
# depend on the code a source takes, not on its numbers; the three left out take code that
# another source here takes too: the plain lat-long (the OpenEXR lat-long runs the same
# grid plus its edge texels), the hcross (the vcross: the same faces, another cross with
# empty cells) and the equal-area octahedral square (the octahedral: the same folded
# square). The Release suite runs all ten with the same bounds.
# The floor, aliasing and convergence tests are left to the Release suite too: most of their
# time is the test's own brute-force reference (up to 384 x 384 points per texel), and the
# resampler's paths they take (the scatter from a lat-long, the gather at 2x and 1:1) are
# those the every-pair sweeps above take under the sanitizers. So are the area filter's
# half-, equal- and double-resolution sweeps (ResampleAreaFilter): they gather between the
# same layouts at the same three ratios as the gather's every-pair sweeps here
# (ExactGatherEveryPair, from half-, same- and double-size sources), and the symmetry
# check at 2x source scale (its 1x gathers and its 4x scatters, the two paths).
# Of the real map's round trips through each layout (CliRealMap), the disc and paraboloid
# ones: their reads and writes are those of every other round trip here, and their
# resampling is the every-pair sweeps' above; on the 1k map they took 107 of the
# sanitizers' 900 seconds.
# So are the tests against other programs (labels peers, engine, slurm) and the install
# test: what they check is the other program's agreement (Blender, ffmpeg, three.js, a
# scheduler, CMake), and the envmap commands they run are the conversions, renders and
# batches the e2e tests run here under the sanitizers; the install test builds a consumer,
# which sanitized static libraries would need sanitized too.
ENVMAP_REQUIRE_PEERS=1 ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
    ctest --output-on-failure -j "$(nproc)" -LE '^(peers|engine|slurm|install)$' \
    -E 'EverySource/.*/src(0|2|9)_|/ExactScatterFloor\.|/ExactGatherFloor\.|/ResampleMinification\.|/ExactGatherConvergence\.|^ExactScatter\.Converges|/ResampleAreaFilter\.|/GridSymmetryOrbits\..*/2x$|/CliRealMap\..*/(angular|mirrorball|paraboloid)$'
