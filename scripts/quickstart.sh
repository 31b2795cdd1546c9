#!/usr/bin/env bash
# Quick start: install what is missing, build, convert the shipped sample light probe to a
# cube map (horizontal cross), and say where the result is.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
"$root/scripts/install-deps.sh"
# Only the library and the CLI: the tests and benchmarks are the test command's.
"$root/scripts/build.sh" -DENVMAP_BUILD_TESTS=OFF -DENVMAP_BUILD_BENCH=OFF
mkdir -p "$root/out"
out="$root/out/sky_cube_hcross.exr"
"$root/build/tools/envmap" to-cube "$root/sample_maps/sky_probe.exr" "$out" \
    --arrangement hcross --force --verbose
echo "envmap: wrote $out"
