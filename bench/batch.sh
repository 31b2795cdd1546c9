#!/usr/bin/env bash
# Batch throughput: 100 generated 1024x512 float lat-longs -> 256 px cube crosses (EXR zip),
# with -j 1 and -j 2, from a cold output folder each time. Usage: bench/batch.sh [build-dir]
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
build="${1:-$root/build}"
envmap="$build/tools/envmap"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
mkdir -p "$work/in"
echo "machine: $(nproc) cores, $(lscpu | sed -n 's/^Model name: *//p')"
"$envmap" generate "$work/in/m000.exr" --layout latlong --size 512 --format float --supersample 1 >/dev/null
for k in $(seq 1 99); do cp "$work/in/m000.exr" "$work/in/m$(printf %03d "$k").exr"; done
cat >"$work/m.json" <<JSON
{"defaults": {"to": "cube", "size": 256, "format": "float"},
 "jobs": [{"input": "$work/in/*.exr", "output": "$work/out/{stem}_cube.exr"}]}
JSON
for j in 1 2; do
    rm -rf "$work/out" && mkdir -p "$work/out"
    start=$(date +%s.%N)
    "$envmap" batch "$work/m.json" -j "$j" -q
    end=$(date +%s.%N)
    t=$(echo "$end - $start" | bc -l)
    printf 'batch of 100 maps, -j %d: %6.2f s  (%5.1f maps/s)\n' "$j" "$t" "$(echo "100 / $t" | bc -l)"
done
start=$(date +%s.%N)
"$envmap" batch "$work/m.json" -j 2 -q
end=$(date +%s.%N)
printf 'rerun, all up to date:      %6.2f s\n' "$(echo "$end - $start" | bc -l)"
