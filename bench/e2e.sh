#!/usr/bin/env bash
# End-to-end timing of the envmap CLI on generated inputs, against an oiiotool copy of the
# same file (the I/O floor) and, when Debian's ffmpeg is installed, ffmpeg's v360 filter.
# Prints median wall time of 3 runs and peak RSS. Usage: bench/e2e.sh [build-dir]
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
build="${1:-$root/build}"
envmap="$build/tools/envmap"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
runs=3

measure() {  # label, command...
    local label="$1"; shift
    local times=() peak=0
    for _ in $(seq $runs); do
        rm -f "$work"/out*
        /usr/bin/time -f "%e %M" -o "$work/time" "$@" >/dev/null 2>"$work/err" || { cat "$work/err"; return 1; }
        read -r t m <"$work/time"
        times+=("$t"); ((m > peak)) && peak=$m
    done
    local med
    med=$(printf '%s\n' "${times[@]}" | sort -n | sed -n "$(((runs + 1) / 2))p")
    printf '%-58s %7.2f s  %7.0f MiB\n' "$label" "$med" "$(echo "$peak / 1024" | bc -l)"
    echo "$med" >"$work/last"
}

command -v /usr/bin/time >/dev/null || { echo "needs /usr/bin/time (apt-get install time)"; exit 1; }
echo "machine: $(nproc) cores, $(awk '/MemTotal/ {printf "%.0f GiB", $2/1048576}' /proc/meminfo), $(lscpu | sed -n 's/^Model name: *//p')"
echo "generating inputs..."
"$envmap" generate "$work/ll4096.exr" --layout latlong --size 2048 --format float --supersample 1 --compression zip >/dev/null
"$envmap" to-cube "$work/ll4096.exr" "$work/cube1024.exr" --size 1024 --arrangement hstrip --format float >/dev/null
"$envmap" generate "$work/probe1000.exr" --layout angular --size 1000 --format float --supersample 1 >/dev/null

measure "oiiotool copy 4096x2048 float EXR (zip)" oiiotool "$work/ll4096.exr" -o "$work/out_copy.exr"
floor=$(cat "$work/last")
measure "envmap to-cube 4096x2048 -> six 1024 faces (area, zip)" "$envmap" to-cube "$work/ll4096.exr" "$work/out_{face}.exr" --size 1024 --arrangement faces --format float --compression zip
cube=$(cat "$work/last")
measure "envmap to-cube ... --compression zips" "$envmap" to-cube "$work/ll4096.exr" "$work/out_{face}.exr" --size 1024 --arrangement faces --format float --compression zips
measure "envmap to-cube ... --filter exact (gathered, 1:1)" "$envmap" to-cube "$work/ll4096.exr" "$work/out_{face}.exr" --size 1024 --arrangement faces --format float --filter exact
measure "envmap to-cube ... --filter bilinear" "$envmap" to-cube "$work/ll4096.exr" "$work/out_{face}.exr" --size 1024 --arrangement faces --format float --filter bilinear
measure "envmap to-latlong cube 1024 -> 4096x2048 (area)" "$envmap" to-latlong "$work/cube1024.exr" "$work/out.exr" --width 4096 --format float
measure "envmap to-cube angular 1000 -> 1024 faces (area)" "$envmap" to-cube "$work/probe1000.exr" "$work/out_{face}.exr" --size 1024 --arrangement faces --format float
printf 'ratio envmap to-cube / oiiotool copy: %.2f\n' "$(echo "$cube / $floor" | bc -l)"
# Image-based lighting (target: at most 1.5 s): the GGX chain of a 256-px cube
# (9 levels) into one KTX2 file, plus 9 SH coefficients; then each alone.
measure "envmap prefilter 4096x2048 -> 256 cube chain KTX2 + --sh" "$envmap" prefilter "$work/ll4096.exr" "$work/out.ktx2" --size 256 --sh "$work/out_sh.json"
measure "envmap irradiance 4096x2048 (9 SH, full resolution)" "$envmap" irradiance "$work/ll4096.exr" --sh "$work/out_sh.json"
measure "envmap to-cube 4096x2048 -> 256 KTX2 with mips" "$envmap" to-cube "$work/ll4096.exr" "$work/out.ktx2" --size 256

# The exact area filter when minifying (16x), against the mip-map filter.
measure "envmap to-cube 4096x2048 -> 256 faces (exact area, 16x)" "$envmap" to-cube "$work/ll4096.exr" "$work/out_{face}.exr" --size 256 --arrangement faces --format float
measure "envmap to-cube 4096x2048 -> 256 faces --filter fast" "$envmap" to-cube "$work/ll4096.exr" "$work/out_{face}.exr" --size 256 --arrangement faces --format float --filter fast

# Extreme minification (target: at most the read plus 50%): a 16384x8192 float
# lat-long (1.6 GB of pixels, 455 MB of zip EXR) to a 256-px cube. Slow to set up (the
# input is generated, 25 s), so only with ENVMAP_BENCH_16K=1. Prints envmap's own split.
if [[ "${ENVMAP_BENCH_16K:-0}" == 1 ]]; then
    "$envmap" generate "$work/ll16k.exr" --layout latlong --size 8192 --format float --supersample 1 --compression zip >/dev/null
    for filter in area fast; do
        for _ in $(seq $runs); do
            /usr/bin/time -f "%e s %M KB" "$envmap" to-cube "$work/ll16k.exr" "$work/out16.exr" --size 256 --filter "$filter" --force -v 2>&1 |
                sed -n "s/^ *\(read .*\)/16384x8192 -> 256 cube, $filter: \1/p; s/^\([0-9.]* s [0-9]* KB\)$/  whole process \1/p"
        done
    done
    rm -f "$work/ll16k.exr"
fi

if command -v ffmpeg >/dev/null; then
    # ffmpeg reads the same EXR; v360 clamps HDR to its pixel format's range.
    measure "ffmpeg v360 e -> c6x1 (1024 faces)" ffmpeg -v error -y -i "$work/ll4096.exr" -vf "v360=e:c6x1:w=6144:h=1024" "$work/out.exr"
    printf 'ratio envmap / ffmpeg: %.2f\n' "$(echo "$cube / $(cat "$work/last")" | bc -l)"
else
    echo "ffmpeg not installed (apt-get install ffmpeg) - skipped"
fi
