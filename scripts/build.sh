#!/usr/bin/env bash
# Configures and builds envmap in Release into build/ (or $ENVMAP_BUILD_DIR).
# A new build folder uses Ninja (scripts/install-deps.sh installs it), which compiles the
# CLI and the tests while the library is still building; an existing folder keeps the
# generator it was configured with.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
build="${ENVMAP_BUILD_DIR:-$root/build}"
# shellcheck source=scripts/generator.sh
source "$root/scripts/generator.sh"
cmake -S "$root" -B "$build" $(cmake_generator "$build") -DCMAKE_BUILD_TYPE=Release "$@" >/dev/null
cmake --build "$build" -j "$(nproc)"
