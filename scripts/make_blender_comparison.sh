#!/usr/bin/env bash
# docs/images/blender_vs_envmap.png: the labelled sky (envmap generate --grid, a lat-long
# without metadata as any downloaded panorama) seen by Blender's perspective camera and by
# envmap to-perspective, side by side. Needs Blender (Debian's blender) and oiiotool.
# Usage: scripts/make_blender_comparison.sh [path/to/envmap]
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
envmap="${1:-$root/build/tools/envmap}"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
# A Radiance .hdr holds no envmap metadata: it is read as the default gl preset.
"$envmap" generate "$work/sky.hdr" --layout latlong --size 512 --grid --force -q
blender -b --factory-startup --python "$root/scripts/blender_views.py" -- picture "$work/sky.hdr" \
    "$work/blender.png" >/dev/null
# yaw = atan2(-x, -z) = atan2(1, -1) = 135 degrees, pitch = asin(0.3 / |d|)
pitch=$(python3 -c 'import math; print(math.degrees(math.asin(0.3 / math.sqrt(2.09))))')
"$envmap" to-perspective "$work/sky.hdr" "$work/envmap.png" --yaw 135 --pitch "$pitch" \
    --fov 100 --size 480x320 --tonemap clamp --force -q
oiiotool "$work/blender.png" --ch R,G,B "$work/envmap.png" --ch R,G,B --mosaic:pad=8 2x1 \
    -o "$root/docs/images/blender_vs_envmap.png"
echo "$root/docs/images/blender_vs_envmap.png"
