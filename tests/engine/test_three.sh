#!/usr/bin/env bash
# A real engine on envmap's files: three.js r187 in Debian's headless chromium (WebGL2 on
# SwiftShader, driven by playwright-core: test_three.mjs) loads the KTX2 cube and the
# Radiance lat-long envmap wrote, renders skybox views and a mirror sphere into a float
# target, and each render is compared with envmap's own to-perspective / render of the
# source map (compare_images.mjs). The same renders with the wrong orientation (the
# environment mirrored; a lat-long written with the default gl preset) must be far off:
# that is what proves the orientation, and which --convention three.js needs.
#   test_three.sh ENVMAP JS_DIR
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
envmap="$1"
js="$2"
chromium="${ENVMAP_CHROMIUM:-/usr/bin/chromium}"
if [[ ! -x "$chromium" ]]; then
    [[ "${ENVMAP_REQUIRE_PEERS:-0}" == 1 ]] && { echo "$chromium is required but missing" >&2; exit 1; }
    echo "$chromium missing: skipped" >&2
    exit 77
fi
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
cp "$here/test_three.mjs" "$here/compare_images.mjs" "$js/"
cd "$work"
q=(-q --force)

# Sources: envmap's labelled grid sky (asymmetric, a sun) and, when ../shared is there, a
# real photographed panorama.
"$envmap" generate grid.exr --layout latlong --size 256 --grid "${q[@]}"
sources=(grid)
venice="$here/../../../shared/maps/polyhaven/venice_sunset_1k.hdr"
if [[ -f "$venice" ]]; then
    "$envmap" to-latlong "$venice" venice.exr --size 256 "${q[@]}"
    sources+=(venice)
fi

jobs="["
sep=""
job() { jobs+="$sep{\"out\": \"$1\", \"spec\": $2}"; sep=","; }
views=("30 20 10" "-70 10 -5")
for s in "${sources[@]}"; do
    "$envmap" to-cube "$s.exr" "$s.ktx2" --size 128 "${q[@]}"
    "$envmap" to-cube "$s.exr" "${s}_b10g11r11.ktx2" --size 128 --format b10g11r11 "${q[@]}"
    "$envmap" to-latlong "$s.exr" "${s}_threejs.hdr" --convention threejs --size 256 "${q[@]}"
    "$envmap" to-latlong "$s.exr" "${s}_gl.hdr" --size 256 "${q[@]}"
    for v in 0 1; do
        read -r yaw pitch roll <<< "${views[$v]}"
        for f in "" --flip; do
            "$envmap" to-perspective "$s.exr" "ref_${s}_view$v$f.pfm" --yaw "$yaw" --pitch "$pitch" \
                --roll "$roll" --fov 90 --size 128x128 $f "${q[@]}"
        done
        # GPUs magnify bilinearly: envmap's bilinear views of the very files three.js loaded
        "$envmap" to-perspective "$s.ktx2" "same_${s}_cube_view$v.pfm" --yaw "$yaw" --pitch "$pitch" \
            --roll "$roll" --fov 90 --size 128x128 --filter bilinear "${q[@]}"
        "$envmap" to-perspective "${s}_threejs.hdr" "same_${s}_hdr_view$v.pfm" --from-convention threejs \
            --yaw "$yaw" --pitch "$pitch" --roll "$roll" --fov 90 --size 128x128 --filter bilinear "${q[@]}"
        for m in "$s.ktx2" "${s}_b10g11r11.ktx2" "${s}_threejs.hdr" "${s}_gl.hdr"; do
            job "three_${m%.*}_view$v.pfm" "{\"map\": \"$m\", \"width\": 128, \"height\": 128, \"fov\": 90, \"yaw\": $yaw, \"pitch\": $pitch, \"roll\": $roll}"
        done
    done
    "$envmap" render "$s.ktx2" "same_${s}_cube_sphere.pfm" --object sphere --eye 1.5,0.8,2.5 \
        --target 0,0,0 --fov 40 --size 192x192 --samples 2 --filter bilinear "${q[@]}"
    for f in "" --flip; do
        "$envmap" render "$s.exr" "ref_${s}_sphere$f.pfm" --object sphere --eye 1.5,0.8,2.5 --target 0,0,0 \
            --fov 40 --size 192x192 --samples 2 $f "${q[@]}"
    done
    for m in "$s.ktx2" "${s}_threejs.hdr"; do
        job "three_${m%.*}_sphere.pfm" "{\"map\": \"$m\", \"width\": 192, \"height\": 192, \"fov\": 40, \"eye\": [1.5, 0.8, 2.5], \"sphere\": true}"
    done
done
jobs+="]"
echo "$jobs" > jobs.json
node "$js/test_three.mjs" "$here" "$work" jobs.json

# The checks are queued and measured by one node process (compare_images.mjs --batch):
# a process per comparison cost more than the renders under load.
queued=()
# check LABEL MAX_TONEMAPPED_MAD REF THREE [mask]: the render matches within the bound
check() { queued+=("check"$'\t'"$1"$'\t'"$2"$'\t'"${*:3}"); }
# far LABEL MIN REF THREE [mask]: the wrong orientation must be off by at least MIN
far() { queued+=("far"$'\t'"$1"$'\t'"$2"$'\t'"${*:3}"); }
disc=(--inside-circle 96,96,86)
for s in "${sources[@]}"; do
    for v in 0 1; do
        check "$s view $v: KTX2 cube = envmap's view of it" 0.004 "same_${s}_cube_view$v.pfm" "three_${s}_view$v.pfm"
        check "$s view $v: .hdr = envmap's view of it" 0.003 "same_${s}_hdr_view$v.pfm" "three_${s}_threejs_view$v.pfm"
        check "$s view $v: KTX2 cube (rgba16f)" 0.01 "ref_${s}_view$v.pfm" "three_${s}_view$v.pfm"
        check "$s view $v: KTX2 cube (b10g11r11)" 0.01 "ref_${s}_view$v.pfm" "three_${s}_b10g11r11_view$v.pfm"
        check "$s view $v: .hdr --convention threejs" 0.01 "ref_${s}_view$v.pfm" "three_${s}_threejs_view$v.pfm"
        far "$s view $v: KTX2 cube vs the mirrored sky" 0.03 "ref_${s}_view$v--flip.pfm" "three_${s}_view$v.pfm"
        far "$s view $v: .hdr written with gl" 0.03 "ref_${s}_view$v.pfm" "three_${s}_gl_view$v.pfm"
    done
    check "$s mirror sphere: KTX2 = envmap's of it" 0.018 "same_${s}_cube_sphere.pfm" "three_${s}_sphere.pfm" "${disc[@]}"
    check "$s mirror sphere: KTX2 cube" 0.018 "ref_${s}_sphere.pfm" "three_${s}_sphere.pfm" "${disc[@]}"
    check "$s mirror sphere: .hdr --convention threejs" 0.018 "ref_${s}_sphere.pfm" "three_${s}_threejs_sphere.pfm" "${disc[@]}"
    # the grid sky is nearly mirror-symmetric seen from here (0.031 measured, twice the
    # match's error); the photographed panorama is not (0.088)
    far "$s mirror sphere vs the mirrored sky" 0.025 "ref_${s}_sphere--flip.pfm" "three_${s}_sphere.pfm" "${disc[@]}"
done
for entry in "${queued[@]}"; do
    IFS=$'\t' read -r _ _ _ args <<<"$entry"
    echo "$args"
done >checks.txt
mapfile -t results < <(node "$js/compare_images.mjs" --batch checks.txt)
((${#results[@]} == ${#queued[@]})) || { echo "compare_images.mjs gave ${#results[@]} of ${#queued[@]} results" >&2; exit 1; }
failures=0
for k in "${!queued[@]}"; do
    IFS=$'\t' read -r kind label bound _ <<<"${queued[$k]}"
    read -r rmse mad <<<"${results[$k]}"
    ok=1
    if [[ "$rmse" == error ]]; then
        ok=0
    elif [[ "$kind" == check ]]; then
        awk -v m="$mad" -v b="$bound" 'BEGIN { exit !(m <= b) }' || ok=0
    else
        awk -v m="$mad" -v b="$bound" 'BEGIN { exit !(m >= b) }' || ok=0
    fi
    if [[ "$kind" == check ]]; then
        printf '%-44s tone-mapped MAD %s (bound %s), relative RMSE %s %s\n' "$label" "$mad" "$bound" \
            "$rmse" "$( ((ok)) && echo ok || echo FAIL)"
    else
        printf '%-44s tone-mapped MAD %s (must be >= %s) %s\n' "$label" "$mad" "$bound" \
            "$( ((ok)) && echo ok || echo FAIL)"
    fi
    ((ok)) || failures=$((failures + 1))
done
if ((failures)); then
    echo "$failures check(s) failed; renders kept in $work"
    trap - EXIT
    exit 1
fi
echo "three.js renders match envmap's"
