#!/usr/bin/env bash
# Installs the Debian 12 packages envmap needs, only those that are missing, so it is a
# no-op (and needs no network) on a machine that already has them.
# --browser also installs Debian's chromium, for the test that opens the analysis report
# in a real headless browser (scripts/test.sh asks for it; the quick start does not).
set -euo pipefail
pkgs=(build-essential cmake ninja-build pkg-config git
      libopenimageio-dev libopenexr-dev libimath-dev libopencolorio-dev
      libcli11-dev nlohmann-json3-dev libgtest-dev libbenchmark-dev
      libtinyobjloader-dev fonts-dejavu-core)
missing=()
for p in "${pkgs[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
# The browser with its recommended packages (fonts, Mesa), as the report test was run.
browser=()
if [[ "${1:-}" == "--browser" ]]; then
    dpkg-query -W -f='${Status}' chromium 2>/dev/null | grep -q "install ok installed" ||
        browser=(chromium)
fi
SUDO=""
[[ $(id -u) -ne 0 ]] && SUDO="sudo"
if ((${#missing[@]} + ${#browser[@]})); then
    echo "envmap: installing ${missing[*]} ${browser[*]}" >&2
    $SUDO apt-get update -qq
fi
if ((${#missing[@]})); then
    DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi
if ((${#browser[@]})); then
    DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq "${browser[@]}" >/dev/null
fi
