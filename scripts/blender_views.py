# Blender (run as `blender -b --factory-startup --python blender_views.py -- MODE ENV OUT`)
# looking at an environment map, for envmap's comparisons against Blender:
#   MODE test:    OUT a folder; raw float EXRs (no view transform, box filter, nearest
#                 texel lookup, one sample): view.exr (a 90-degree perspective view along
#                 (1, 2, 0.5)), ball.exr (an orthographic mirror sphere seen from +X),
#                 sphere.exr (the mirror sphere in perspective). tests/e2e/test_peers.cpp.
#   MODE picture: OUT a PNG; a 100-degree view along (1, -1, 0.3), Standard view transform,
#                 for docs/images/blender_vs_envmap.png (scripts/make_blender_comparison.sh).
# Directions are Blender's, Z up.
import bpy, math, sys
from mathutils import Vector

mode, env, out = sys.argv[sys.argv.index("--") + 1:][:3]
test = mode == "test"
scene = bpy.context.scene
for o in list(scene.objects):
    bpy.data.objects.remove(o)
world = bpy.data.worlds.new("env"); scene.world = world; world.use_nodes = True
nt = world.node_tree; nt.nodes.clear()
tex = nt.nodes.new("ShaderNodeTexEnvironment"); tex.image = bpy.data.images.load(env)
if test:
    tex.image.colorspace_settings.name = "Non-Color"; tex.interpolation = "Closest"
bg = nt.nodes.new("ShaderNodeBackground"); wo = nt.nodes.new("ShaderNodeOutputWorld")
nt.links.new(tex.outputs[0], bg.inputs[0]); nt.links.new(bg.outputs[0], wo.inputs[0])
c = scene.cycles
scene.render.engine = "CYCLES"; c.device = "CPU"; c.use_denoising = False
scene.render.resolution_percentage = 100
if test:
    c.samples = 1; c.pixel_filter_type = "BOX"; c.filter_width = 0.01; c.blur_glossy = 0
    c.sample_clamp_direct = 0; c.sample_clamp_indirect = 0; c.max_bounces = 4
    c.glossy_bounces = 4
    scene.view_settings.view_transform = "Raw"; scene.view_settings.look = "None"
    scene.render.image_settings.file_format = "OPEN_EXR"
    scene.render.image_settings.color_depth = "32"
else:
    c.samples = 4
    scene.view_settings.view_transform = "Standard"
    scene.render.image_settings.file_format = "PNG"
cam = bpy.data.objects.new("cam", bpy.data.cameras.new("cam")); scene.collection.objects.link(cam)
scene.camera = cam; cam.data.sensor_fit = "HORIZONTAL"

def shoot(path, eye, target, w, h, fov=None, ortho=None):
    cam.location = Vector(eye)
    cam.rotation_euler = (Vector(target) - Vector(eye)).to_track_quat("-Z", "Y").to_euler()
    if ortho: cam.data.type = "ORTHO"; cam.data.ortho_scale = ortho
    else: cam.data.type = "PERSP"; cam.data.angle = math.radians(fov)
    scene.render.resolution_x = w; scene.render.resolution_y = h
    scene.render.filepath = path; bpy.ops.render.render(write_still=True)

if not test:
    # Blender (1, -1, 0.3) is envmap's (-1, 0.3, 1) for a gl panorama: (x, y, z) -> (y, z, x).
    shoot(out, (0, 0, 0), (1, -1, 0.3), 480, 320, fov=100)
    sys.exit(0)
shoot(out + "/view.exr", (0, 0, 0), (1, 2, 0.5), 96, 64, fov=90)
bpy.ops.mesh.primitive_uv_sphere_add(segments=256, ring_count=128, radius=1)
ball = bpy.context.active_object; bpy.ops.object.shade_smooth()
mat = bpy.data.materials.new("mirror"); mat.use_nodes = True; mt = mat.node_tree; mt.nodes.clear()
g = mt.nodes.new("ShaderNodeBsdfGlossy"); g.inputs["Roughness"].default_value = 0
g.inputs["Color"].default_value = (1, 1, 1, 1)
mo = mt.nodes.new("ShaderNodeOutputMaterial"); mt.links.new(g.outputs[0], mo.inputs[0])
ball.data.materials.append(mat)
shoot(out + "/ball.exr", (50, 0, 0), (0, 0, 0), 64, 64, ortho=2.0)
shoot(out + "/sphere.exr", (3, -2, 1.5), (0, 0, 0), 96, 96, fov=40)
