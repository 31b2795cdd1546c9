#!/usr/bin/env bash
# Installs the Debian 12 packages envmap needs, only those that are missing, so it is a
# no-op (and needs no network) on a machine that already has them.
# --browser also installs Debian's chromium, for the test that opens the analysis report
# in a real headless browser (scripts/test.sh asks for it; the quick start does not).
set -euo pipefail
pkgs=(build-essential cmake pkg-config git
      libopenimageio-dev libopenexr-dev libimath-dev libopencolorio-dev
      libcli11-dev nlohmann-json3-dev libgtest-dev libbenchmark-dev
      fonts-dejavu-core)
[[ "${1:-}" == "--browser" ]] && pkgs+=(chromium)
missing=()
for p in "${pkgs[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
    echo "envmap: installing ${missing[*]}" >&2
    SUDO=""
    [[ $(id -u) -ne 0 ]] && SUDO="sudo"
    $SUDO apt-get update -qq
    DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi
