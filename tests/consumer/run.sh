#!/usr/bin/env bash
# Installs the build into a temporary prefix, builds tests/consumer against it with
# find_package(envmap) (nothing of the build tree on its paths) and runs it on a sample map.
# The written cross must read back through the installed CLI as a 64-px cube.
#   run.sh BUILD_DIR SOURCE_DIR
set -euo pipefail
build="$(realpath "$1")" src="$(realpath "$2")"
T="$(mktemp -d /tmp/envmap-consumer.XXXXXX)"
trap 'rm -rf --one-file-system "$T"' EXIT
cmake --install "$build" --prefix "$T/prefix" >"$T/install.log"
for internal in core/resample core/layouts core/detail io/detail; do
    [[ ! -e "$T/prefix/include/envmap/$internal" ]] || { echo "FAIL: $internal installed"; exit 1; }
done
if grep -rn "envmap/[a-z]*/\(detail\|resample\|layouts\)/" "$T/prefix/include"; then
    echo "FAIL: an installed header includes an internal one"
    exit 1
fi
cp -r "$src/tests/consumer" "$T/consumer"
generator=()
command -v ninja >/dev/null && generator=(-G Ninja)
cmake -S "$T/consumer" -B "$T/build" "${generator[@]}" -DCMAKE_BUILD_TYPE=Release \
    -DCMAKE_PREFIX_PATH="$T/prefix" >"$T/configure.log" || { cat "$T/configure.log"; exit 1; }
cmake --build "$T/build" >"$T/build.log" || { cat "$T/build.log"; exit 1; }
"$T/build/lat_long_to_cube" "$src/sample_maps/sky_latlong.exr" "$T/cross.exr"
info="$("$T/prefix/bin/envmap" info "$T/cross.exr")"
echo "$info" | head -3
grep -q "64 px faces" <<<"$info" || { echo "FAIL: the cross does not read back as a 64-px cube"; exit 1; }
echo "PASS: a project built against the installed package converted a map"
