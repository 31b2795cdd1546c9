#!/usr/bin/env bash
# Runs the envmap commands of the README's ```sh blocks as written, one after the other in
# one fresh folder, as a reader who follows the README does: each must exit 0 and leave no
# temporary file. The folder holds the sample maps the repo ships and, for the files the
# README names as the reader's own, stand-ins made first (the real ones from ../shared when
# it is there).
#
#   readme_commands.sh ENVMAP README PART [SHARED]
#
# PART is `examples` (the commands and previews), `ibl` (the sample sky and image-based
# lighting, which reads it) or `analysis` (analysis and comparison), so that each run stays
# well under a minute beside other work. Every ```sh block with an envmap command must
# belong to one part: a new section fails here until it is assigned.
set -euo pipefail
envmap="$(realpath "$1")"
readme="$(realpath "$2")"
part="$3"
shared="${4:-}"
repo="$(dirname "$readme")"

declare -A part_of=(
    ["Commands"]=examples
    ["Previews: \`render\` and \`to-perspective\`"]=examples
    ["Sample maps and \`generate\`"]=ibl
    ["Image-based lighting: \`irradiance\`, \`prefilter\`, \`brdf-lut\`"]=ibl
    ["Analysis and comparison"]=analysis
)

# "heading<TAB>command" for every envmap line of a ```sh block ("$ " prompts dropped).
commands="$(awk '
    /^## / { heading = substr($0, 4) }
    /^```sh/ { inside = 1; next }
    /^```/ { inside = 0; next }
    inside && /^(\$ )?envmap / { sub(/^\$ /, ""); print heading "\t" $0 }
' "$readme")"
[[ -n "$commands" ]] || { echo "no envmap command in $readme" >&2; exit 1; }

unassigned=0
while IFS=$'\t' read -r heading _; do
    if [[ -z "${part_of[$heading]+x}" ]]; then
        echo "README section '$heading' has envmap commands but no part in $0" >&2
        unassigned=1
    fi
done <<<"$commands"
((unassigned == 0)) || exit 1

work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
cd "$work"
cp -r "$repo/sample_maps" .
bin="$work/.bin"
mkdir "$bin"
ln -s "$envmap" "$bin/envmap"
export PATH="$bin:$PATH"

if [[ "$part" == examples ]]; then
    # The reader's own files the README names: Debevec's probe and a Poly Haven HDRI (the
    # real ones when ../shared has them), an angular probe, and a small mesh.
    if [[ -n "$shared" && -f "$shared/maps/debevec/grace_probe.hdr" ]]; then
        cp "$shared/maps/debevec/grace_probe.hdr" .
    else
        envmap to-angular sample_maps/sky_latlong.exr grace_probe.hdr --size 256 -q
    fi
    if [[ -n "$shared" && -f "$shared/maps/polyhaven/venice_sunset_1k.hdr" ]]; then
        cp "$shared/maps/polyhaven/venice_sunset_1k.hdr" .
    else
        envmap to-latlong sample_maps/sky_latlong.exr venice_sunset_1k.hdr -q
    fi
    cp sample_maps/sky_probe.exr probe.exr
    # an octahedron, 8 triangles
    cat >bunny.obj <<'OBJ'
v 1 0 0
v -1 0 0
v 0 1 0
v 0 -1 0
v 0 0 1
v 0 0 -1
f 1 3 5
f 3 2 5
f 2 4 5
f 4 1 5
f 3 1 6
f 2 3 6
f 4 2 6
f 1 4 6
OBJ
fi

n=0
while IFS=$'\t' read -r heading command; do
    [[ "${part_of[$heading]}" == "$part" ]] || continue
    n=$((n + 1))
    start=$(date +%s%N)
    if ! out="$(bash -c "$command" 2>&1)"; then
        echo "FAILED ($heading): $command" >&2
        echo "$out" >&2
        exit 1
    fi
    left="$(find . -name '*.envmap-tmp-*' | head -1)"
    if [[ -n "$left" ]]; then
        echo "FAILED ($heading): $command left $left" >&2
        exit 1
    fi
    printf '%6.2f s  %s\n' "$(awk -v a="$start" -v b="$(date +%s%N)" 'BEGIN { print (b - a) / 1e9 }')" "$command"
done <<<"$commands"
((n > 0)) || { echo "no command of part '$part' in $readme" >&2; exit 1; }
echo "$n README commands of part '$part' ran"
