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

# A triangle mesh: a (2, 3) torus knot tube written as OBJ quads without normals (envmap
# computes smooth normals), around the Frenet frame of the curve.
awk 'BEGIN {
    U = 240; V = 24; r = 0.42; pi = atan2(0, -1)
    for (i = 0; i < U; i++) {
        t = 2 * pi * i / U
        # curve, first and second derivatives
        cx = (2 + cos(3*t)) * cos(2*t); cy = sin(3*t); cz = (2 + cos(3*t)) * sin(2*t)
        dx = -3*sin(3*t)*cos(2*t) - 2*(2 + cos(3*t))*sin(2*t); dy = 3*cos(3*t)
        dz = -3*sin(3*t)*sin(2*t) + 2*(2 + cos(3*t))*cos(2*t)
        ex = -9*cos(3*t)*cos(2*t) + 12*sin(3*t)*sin(2*t) - 4*(2 + cos(3*t))*cos(2*t)
        ey = -9*sin(3*t)
        ez = -9*cos(3*t)*sin(2*t) - 12*sin(3*t)*cos(2*t) - 4*(2 + cos(3*t))*sin(2*t)
        l = sqrt(dx*dx + dy*dy + dz*dz); tx = dx/l; ty = dy/l; tz = dz/l
        k = ex*tx + ey*ty + ez*tz; nx = ex - k*tx; ny = ey - k*ty; nz = ez - k*tz
        l = sqrt(nx*nx + ny*ny + nz*nz); nx /= l; ny /= l; nz /= l
        bx = ty*nz - tz*ny; by = tz*nx - tx*nz; bz = tx*ny - ty*nx
        for (j = 0; j < V; j++) {
            a = 2 * pi * j / V
            printf "v %.6f %.6f %.6f\n", cx + r*(cos(a)*nx + sin(a)*bx), cy + r*(cos(a)*ny + sin(a)*by), cz + r*(cos(a)*nz + sin(a)*bz)
        }
    }
    for (i = 0; i < U; i++) for (j = 0; j < V; j++) {
        a = i*V + j + 1; b = ((i+1)%U)*V + j + 1; c = ((i+1)%U)*V + (j+1)%V + 1; d = i*V + (j+1)%V + 1
        print "f", a, b, c, d
    }
}' > "$tmp/knot.obj"
"$envmap" render "$root/sample_maps/sky_probe.exr" "$out/render_mesh_knot.png" --mesh "$tmp/knot.obj" \
    --size 400x300 --mirror-floor --eye 0,0.9,3.4 --target 0,-0.15,0 --fov 50 --exposure -0.5 "${q[@]}"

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
# Image-based lighting: a photographed sky (Poly Haven's venice_sunset_1k, CC0) prefiltered
# into a 5-level GGX chain (roughness 0, 0.25, 0.5, 0.75, 1), each level's cross above a
# mirror sphere lit by that level (what an engine shows at that roughness, before the
# split sum's BRDF scale). oiiotool only assembles the tiles.
venice="$root/../shared/maps/polyhaven/venice_sunset_1k.hdr"
if [[ -f "$venice" ]]; then
    "$envmap" prefilter "$venice" "$tmp/ibl_{level}.exr" --size 128 --levels 5 --format float "${q[@]}"
    tiles=()
    for k in 0 1 2 3 4; do
        "$envmap" to-cube "$tmp/ibl_$k.exr" "$tmp/ibl_cross_$k.png" --size $((128 >> k)) \
            --format uint8 --tonemap filmic --exposure -1 "${q[@]}"
        oiiotool "$tmp/ibl_cross_$k.png" --resize:filter=box 192x144 -o "$tmp/ibl_tile_$k.png"
        tiles+=("$tmp/ibl_tile_$k.png")
    done
    for k in 0 1 2 3 4; do
        "$envmap" render "$tmp/ibl_$k.exr" "$tmp/ibl_sphere_$k.png" --object sphere --size 192x144 \
            --eye 0,0.3,3.2 --target 0,0,0 --fov 50 --exposure -1 "${q[@]}"
        tiles+=("$tmp/ibl_sphere_$k.png")
    done
    oiiotool "${tiles[@]}" --mosaic:pad=4 5x2 -o "$out/ibl_prefiltered_chain.png"
fi
ls -l "$out"
