#!/usr/bin/env bash
# KTX2 and DDS files from to-cube, to-latlong, prefilter and irradiance, in every texel
# format, read back by readers envmap did not write (check_textures.mjs: ktx-parse,
# Babylon.js' DDS reader) and compared with float references envmap writes as PFM; and
# by envmap itself, as inputs.
#   test_textures.sh ENVMAP JS_DIR
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
envmap="$1"
js="$2"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
cp "$here/check_textures.mjs" "$js/"
src="$here/../../sample_maps/sky_probe.exr"
cd "$work"
q=(-q --force)

"$envmap" to-cube "$src" cube_ref.pfm --arrangement hstrip --size 32 "${q[@]}"
"$envmap" to-latlong "$src" latlong_ref.pfm --size 32 "${q[@]}"
"$envmap" prefilter "$src" pre_ref_{level}.pfm --arrangement hstrip --size 16 --samples 64 "${q[@]}"
"$envmap" irradiance "$src" -o irr_ref.pfm --layout cube --arrangement hstrip --size 8 "${q[@]}"
cases="["
sep=""
add() { cases+="$sep$1"; sep=","; }
cube_keys='"keys": {"envmap:layout": "cube", "envmap:convention": "gl"}'
for ext in ktx2 dds; do
    for fmt in rgba16f rgba32f b10g11r11 e5b9g9r9; do
        "$envmap" to-cube "$src" "cube_$fmt.$ext" --size 32 --format "$fmt" "${q[@]}"
        add "{\"texture\": \"cube_$fmt.$ext\", \"format\": \"$fmt\", \"faces\": 6, \"mips-of\": \"cube_ref.pfm\", $cube_keys}"
    done
    "$envmap" prefilter "$src" "pre.$ext" --size 16 --samples 64 "${q[@]}"
    levels='"pre_ref_0.pfm", "pre_ref_1.pfm", "pre_ref_2.pfm", "pre_ref_3.pfm", "pre_ref_4.pfm"'
    add "{\"texture\": \"pre.$ext\", \"format\": \"rgba16f\", \"faces\": 6, \"levels\": [$levels],
          \"keys\": {\"envmap:roughnessPerLevel\": \"0,0.25,0.5,0.75,1\", \"envmap:roughnessMapping\": \"linear: level / (levels - 1); alpha = r^2\"}}"
    "$envmap" irradiance "$src" -o "irr.$ext" --layout cube --size 8 --format e5b9g9r9 "${q[@]}"
    add "{\"texture\": \"irr.$ext\", \"format\": \"e5b9g9r9\", \"faces\": 6, \"levels\": [\"irr_ref.pfm\"]}"
done
"$envmap" to-latlong "$src" latlong.ktx2 --size 32 --format rgba32f "${q[@]}"
add '{"texture": "latlong.ktx2", "format": "rgba32f", "faces": 1, "mips-of": "latlong_ref.pfm", "keys": {"envmap:layout": "latlong"}}'
cases+="]"
echo "$cases" > cases.json

# What a texture cannot hold is refused, naming the file, and nothing is written.
if "$envmap" to-cube "$src" bad.ktx2 --convention hdrshop -q 2> err.txt; then
    echo "FAIL: an hdrshop cube was written to a KTX2 file"; exit 1
fi
grep -q "bad.ktx2: a texture file's cube faces are OpenGL's" err.txt || { cat err.txt; exit 1; }
[[ ! -e bad.ktx2 ]] || { echo "FAIL: bad.ktx2 left behind"; exit 1; }

# envmap reads its textures back: level 0 as a cube, converted like any map. From the
# float textures, the same lat-long as from the float reference; from the others, within
# their rounding (measured relative RMSE: rgba16f 1.6e-4, e5b9g9r9 7.9e-4).
"$envmap" to-latlong cube_ref.pfm back_ref.exr --from cube --from-arrangement hstrip --size 32 \
    --format float "${q[@]}"
for t in cube_rgba32f.ktx2:1e-6 cube_rgba32f.dds:1e-6 cube_e5b9g9r9.dds:1.5e-3 cube_rgba16f.ktx2:4e-4; do
    "$envmap" to-latlong "${t%%:*}" back.exr --size 32 --format float "${q[@]}"
    "$envmap" compare back_ref.exr back.exr --fail-above "${t##*:}" >/dev/null ||
        { echo "FAIL: ${t%%:*} read back differs (bound ${t##*:})"; "$envmap" compare back_ref.exr back.exr; exit 1; }
done
"$envmap" info cube_rgba16f.ktx2 | grep -q "cube (hstrip, 32 px faces).*envmap:layout metadata" ||
    { echo "FAIL: info on a KTX2 cube"; "$envmap" info cube_rgba16f.ktx2; exit 1; }

node "$js/check_textures.mjs" cases.json
