#!/usr/bin/env bash
# Installs the Debian 12 packages envmap needs, only those that are missing, so it is a
# no-op (and needs no network) on a machine that already has them.
#
#   install-deps.sh           what building the library and the CLI needs (the quick start)
#   install-deps.sh --tests   that, plus what the test suite and benchmarks need: GoogleTest,
#                             Google Benchmark, and the real peers the tests run (chromium,
#                             Blender, ffmpeg, OpenImageIO's and OpenEXR's command-line tools,
#                             a single-node SLURM: slurmctld, slurmd, the client, munge;
#                             Node.js and npm for the engine tests' npm packages)
#
# openimageio-tools is in the first group although envmap runs none of its programs:
# Debian's OpenImageIO CMake config imports their targets (OpenImageIO::iconvert, ...) and
# fails the configure step when the binaries are absent; libopenimageio-dev does not
# depend on it.
set -euo pipefail
build=(build-essential cmake ninja-build pkg-config
       libopenimageio-dev openimageio-tools libopenexr-dev libimath-dev libopencolorio-dev
       libcli11-dev nlohmann-json3-dev libtinyobjloader-dev libpng-dev fonts-dejavu-core)
# Installed without their recommended packages: nothing here needs them.
tests=(libgtest-dev libbenchmark-dev openexr bc blender ffmpeg
       slurmctld slurmd slurm-client munge)
# Installed with their recommended packages (fonts, Mesa), as the browser tests were run.
peers=(chromium)

want_tests=0
case "${1:-}" in
    "") ;;
    --tests) want_tests=1 ;;
    *) echo "usage: $0 [--tests]" >&2; exit 2 ;;
esac

missing() {
    for p in "$@"; do
        dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || echo "$p"
    done
}
mapfile -t plain < <(missing "${build[@]}")
with_recommends=()
if ((want_tests)); then
    mapfile -t -O "${#plain[@]}" plain < <(missing "${tests[@]}")
    mapfile -t with_recommends < <(missing "${peers[@]}")
    # Node.js and npm for the engine tests' npm packages (tests/engine): Debian's, unless the
    # machine has a Node.js with its npm already (a package named otherwise, like NodeSource's).
    command -v npm >/dev/null || plain+=(nodejs npm)
fi
((${#plain[@]} + ${#with_recommends[@]})) || exit 0

SUDO=""
[[ $(id -u) -ne 0 ]] && SUDO="sudo"
echo "envmap: installing ${plain[*]} ${with_recommends[*]}" >&2
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
if ((${#plain[@]})); then
    $SUDO apt-get install -y -qq --no-install-recommends "${plain[@]}" >/dev/null
fi
if ((${#with_recommends[@]})); then
    $SUDO apt-get install -y -qq "${with_recommends[@]}" >/dev/null
fi
