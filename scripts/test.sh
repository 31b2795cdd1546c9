#!/usr/bin/env bash
# Install what is missing, build, and run the whole test suite through ctest.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
"$root/scripts/install-deps.sh" --tests
"$root/scripts/build.sh" -DENVMAP_BUILD_TESTS=ON -DENVMAP_BUILD_BENCH=ON
cd "${ENVMAP_BUILD_DIR:-$root/build}"
# The checks against real tools (tests/e2e/test_peers.cpp) fail instead of skipping when a
# peer is missing: the line above installed them. ENVMAP_CTEST_ARGS: more ctest arguments
# (a label, -L core, or a name, -R Resample; docs/testing.md lists the labels).
read -ra extra <<<"${ENVMAP_CTEST_ARGS:-}"
ENVMAP_REQUIRE_PEERS=1 ctest --output-on-failure -j "$(nproc)" "${extra[@]}"
