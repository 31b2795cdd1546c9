#!/usr/bin/env bash
# Install what is missing, build, and run the whole test suite through ctest.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
"$root/scripts/install-deps.sh" --tests
"$root/scripts/build.sh" -DENVMAP_BUILD_TESTS=ON -DENVMAP_BUILD_BENCH=ON
cd "${ENVMAP_BUILD_DIR:-$root/build}"
ctest --output-on-failure -j "$(nproc)"
