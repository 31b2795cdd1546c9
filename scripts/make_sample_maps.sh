#!/usr/bin/env bash
# Regenerates sample_maps/ with `envmap generate` (deterministic: the same build writes
# the same pixels). Usage: scripts/make_sample_maps.sh [path/to/envmap]
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
envmap="${1:-$root/build/tools/envmap}"
out="$root/sample_maps"
mkdir -p "$out"
"$envmap" generate "$out/sky_probe.exr"   --layout angular --size 256 --format half --compression zip --force
"$envmap" generate "$out/sky_latlong.exr" --layout latlong --size 256 --format half --compression zip --force
"$envmap" generate "$out/sky_cross.hdr"   --layout cube --arrangement vcross --size 64 --force
"$envmap" generate "$out/grid_latlong.exr" --layout latlong --size 128 --grid --format half --compression zip --force
