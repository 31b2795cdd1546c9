#!/usr/bin/env bash
# Seed corpus for fuzz_convert: tiny maps in every format and layout, made by envmap from
# the shipped samples and (when present) from ../shared/maps, plus the OpenEXR fuzz cases.
# Usage: fuzz/make_corpus.sh ENVMAP_EXE OUT_DIR
set -euo pipefail
envmap="$1"; out="$2"
root="$(cd "$(dirname "$0")/.." && pwd)"
mkdir -p "$out"
i=0
for src in "$root"/sample_maps/*.exr "$root"/sample_maps/*.hdr "$root"/../shared/maps/openexr-images/*LatLong.exr \
           "$root"/../shared/maps/polyhaven/*.hdr; do
    [[ -f "$src" ]] || continue
    for ext in exr hdr png; do
        "$envmap" to-latlong "$src" "$out/ll$i.$ext" --width 16 --force -q 2>/dev/null || true
        "$envmap" to-cube "$src" "$out/cube$i.$ext" --size 4 --force -q 2>/dev/null || true
        "$envmap" to-angular "$src" "$out/ang$i.$ext" --size 8 --force -q 2>/dev/null || true
    done
    "$envmap" to-cube "$src" "$out/exr$i.exr" --size 4 --arrangement exr --convention openexr --force -q 2>/dev/null || true
    for fmt in rgba16f e5b9g9r9; do
        "$envmap" to-cube "$src" "$out/tex$i$fmt.ktx2" --size 4 --format "$fmt" --force -q 2>/dev/null || true
        "$envmap" to-latlong "$src" "$out/tex$i$fmt.dds" --width 16 --format "$fmt" --force -q 2>/dev/null || true
    done
    i=$((i + 1))
done
cp "$root"/../shared/bad-input/openexr-fuzz/* "$out"/ 2>/dev/null || true
echo "$(ls "$out" | wc -l) seeds in $out"
