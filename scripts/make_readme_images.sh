#!/usr/bin/env bash
# Regenerates the README's pictures in docs/images/ with envmap itself (deterministic for a
# build). The WavyLines comparison needs ../shared/maps (OpenEXR's sample images, BSD-3,
# Industrial Light & Magic) and is skipped without it.
# Usage: scripts/make_readme_images.sh [path/to/envmap]
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
envmap="${1:-$root/build/tools/envmap}"
out="$root/docs/images"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
mkdir -p "$out"
q=(--force -q)

# One environment, every layout: the procedural sky with its labelled orientation grid.
"$envmap" generate "$tmp/grid.exr" --layout latlong --size 512 --grid --format float "${q[@]:0:1}" >/dev/null
png=(--format uint8 --tonemap filmic --exposure -0.5 "${q[@]}")
"$envmap" to-latlong "$tmp/grid.exr" "$out/layout_latlong.png" --width 512 "${png[@]}"
"$envmap" to-cube "$tmp/grid.exr" "$out/layout_cube_hcross.png" --size 96 "${png[@]}"
"$envmap" to-angular "$tmp/grid.exr" "$out/layout_angular.png" --size 256 "${png[@]}"
"$envmap" to-mirrorball "$tmp/grid.exr" "$out/layout_mirrorball.png" --size 256 "${png[@]}"
"$envmap" to-paraboloid "$tmp/grid.exr" "$out/layout_paraboloid.png" --size 192 "${png[@]}"
"$envmap" to-octahedral "$tmp/grid.exr" "$out/layout_octahedral.png" --size 256 "${png[@]}"
"$envmap" to-octahedral "$tmp/grid.exr" "$out/layout_octahedral_equal_area.png" --size 256 \
    --equal-area "${png[@]}"
"$envmap" to-perspective "$tmp/grid.exr" "$out/perspective_yaw0.png" --size 320x240 --fov 90 \
    --exposure -0.5 --tonemap filmic "${q[@]}"

# Previews from the shipped sample probe.
"$envmap" render "$root/sample_maps/sky_probe.exr" "$out/render_sphere.png" --size 400x300 \
    --mirror-floor --eye 0,0.6,4.2 --target 0,-0.2,0 --fov 45 --exposure -0.5 "${q[@]}"
"$envmap" render "$tmp/grid.exr" "$out/render_torus_grid.png" --object torus --size 400x300 \
    --eye 0,1.6,3.6 --fov 45 --exposure -0.5 "${q[@]}"
"$envmap" render "$tmp/grid.exr" "$out/render_cube_grid.png" --object cube --size 400x300 --rotate 25,10,0 \
    --eye 2.2,1.8,3 --fov 45 --exposure -0.5 "${q[@]}"

# OpenEXR's seam test: its lat-long converted by envmap to OpenEXR's cube, next to the
# cube the OpenEXR authors made, and the difference (x 16) on a lat-long.
wavy="$root/../shared/maps/openexr-images"
if [[ -f "$wavy/WavyLinesLatLong.exr" ]]; then
    "$envmap" to-cube "$wavy/WavyLinesLatLong.exr" "$tmp/wavy_cube.exr" --convention openexr --size 256 \
        "${q[@]}"
    "$envmap" to-cube "$wavy/WavyLinesCube.exr" "$out/wavy_original_hcross.png" --size 128 \
        --format uint8 "${q[@]}"
    "$envmap" to-cube "$tmp/wavy_cube.exr" "$out/wavy_envmap_hcross.png" --size 128 \
        --format uint8 "${q[@]}"
    "$envmap" compare "$wavy/WavyLinesCube.exr" "$tmp/wavy_cube.exr" --diff "$tmp/diff.exr" \
        --diff-width 512 --json > "$out/wavy_compare.json"
    "$envmap" to-latlong "$tmp/diff.exr" "$out/wavy_difference_x16.png" --width 512 \
        --exposure 4 --format uint8 "${q[@]}"
fi
ls -l "$out"
