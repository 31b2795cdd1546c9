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
cat >"$work/view.py" <<'PY'
import bpy, math, sys
from mathutils import Vector
env, out = sys.argv[sys.argv.index("--") + 1:][:2]
scene = bpy.context.scene
for o in list(scene.objects):
    bpy.data.objects.remove(o)
world = bpy.data.worlds.new("env"); scene.world = world; world.use_nodes = True
nt = world.node_tree; nt.nodes.clear()
tex = nt.nodes.new("ShaderNodeTexEnvironment"); tex.image = bpy.data.images.load(env)
bg = nt.nodes.new("ShaderNodeBackground"); wo = nt.nodes.new("ShaderNodeOutputWorld")
nt.links.new(tex.outputs[0], bg.inputs[0]); nt.links.new(bg.outputs[0], wo.inputs[0])
scene.render.engine = "CYCLES"; scene.cycles.samples = 4; scene.cycles.use_denoising = False
scene.view_settings.view_transform = "Standard"
scene.render.resolution_x, scene.render.resolution_y = 480, 320
scene.render.resolution_percentage = 100
cam = bpy.data.objects.new("cam", bpy.data.cameras.new("cam")); scene.collection.objects.link(cam)
scene.camera = cam; cam.data.sensor_fit = "HORIZONTAL"; cam.data.angle = math.radians(100)
# Blender (1, -1, 0.3) is envmap's (-1, 0.3, 1) for a gl panorama: (x, y, z) -> (y, z, x).
cam.rotation_euler = Vector((1, -1, 0.3)).to_track_quat("-Z", "Y").to_euler()
scene.render.image_settings.file_format = "PNG"; scene.render.filepath = out
bpy.ops.render.render(write_still=True)
PY
blender -b --factory-startup --python "$work/view.py" -- "$work/sky.hdr" "$work/blender.png" >/dev/null
# yaw = atan2(-x, -z) = atan2(1, -1) = 135 degrees, pitch = asin(0.3 / |d|)
pitch=$(python3 -c 'import math; print(math.degrees(math.asin(0.3 / math.sqrt(2.09))))')
"$envmap" to-perspective "$work/sky.hdr" "$work/envmap.png" --yaw 135 --pitch "$pitch" \
    --fov 100 --size 480x320 --tonemap clamp --force -q
oiiotool "$work/blender.png" --ch R,G,B "$work/envmap.png" --ch R,G,B --mosaic:pad=8 2x1 \
    -o "$root/docs/images/blender_vs_envmap.png"
echo "$root/docs/images/blender_vs_envmap.png"
