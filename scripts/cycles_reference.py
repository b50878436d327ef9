# Blender (3.4+) script: builds the reference scene `pelage render --export-reference DIR`
# wrote and renders it with Cycles. Run by scripts/cycles-reference:
#
#   blender -b --factory-startup --python scripts/cycles_reference.py -- DIR OUT.png \
#       [--samples N] [--blend OUT.blend] [--hair-model principled|diffuse|flat] [--hair on|off]
#
# Every hair becomes a curve (a mesh of the hairs' polylines turned into curves by a geometry
# node group, so millions of them are made with numpy, not one by one), rendered as real 3D
# curves with the Principled Hair BSDF (Chiang et al. 2016) coloured directly by each hair's
# colour (its "Direct Coloring": the colour is what the hair looks like after multiple
# scattering). The skin and the ground get a Principled BSDF over their base-colour maps. The
# coordinates are pelage's (Y up); the camera, the sun and the world's gradient are set in them.
# Units (see pelage-asset's reference_scene.rs): a sun of pi times pelage's light, a world of
# pelage's ambient (sky above, ground colour below, blended so that a surface's irradiance
# follows the normal as pelage's hemisphere light does), seen by the camera as pelage's
# background. Prints one line `PELAGE_CYCLES {json}` with what it built and the render time.

import json
import math
import os
import sys
import time

import bpy
import numpy as np
from mathutils import Matrix, Vector

argv = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
if len(argv) < 2:
    print("usage: blender -b --python cycles_reference.py -- DIR OUT.png [--samples N]", file=sys.stderr)
    sys.exit(2)
folder, out = argv[0], os.path.abspath(argv[1])
opts = {"--samples": "64", "--blend": None, "--hair-model": "principled", "--hair": "on"}
rest = argv[2:]
while rest:
    key = rest.pop(0)
    if key not in opts or not rest:
        print(f"cycles_reference.py: unknown or incomplete option {key}", file=sys.stderr)
        sys.exit(2)
    opts[key] = rest.pop(0)
samples = int(opts["--samples"])

path = os.path.join(folder, "reference.json")
try:
    ref = json.load(open(path))
except (OSError, ValueError) as e:
    print(f"{path}: {e}", file=sys.stderr)
    sys.exit(1)
if ref.get("format") != "pelage reference scene 1":
    print(f"{path}: not a pelage reference scene (format {ref.get('format')!r})", file=sys.stderr)
    sys.exit(1)


def array(a, dtype=np.float32):
    data = np.fromfile(os.path.join(folder, a["file"]), dtype=dtype)
    want = a["count"] * a["components"]
    if data.size != want:
        print(f"{a['file']}: {data.size} values, the scene says {want}", file=sys.stderr)
        sys.exit(1)
    return data.reshape(-1, a["components"]) if a["components"] > 1 else data


bpy.ops.wm.read_factory_settings(use_empty=True)
scene = bpy.context.scene
scene.render.engine = "CYCLES"
scene.cycles.device = "CPU"
scene.cycles.samples = samples
scene.cycles.use_denoising = False
scene.cycles.seed = 0
scene.cycles.use_adaptive_sampling = False
# Hair needs its bounces: the light a pale coat shows has been through many hairs.
scene.cycles.max_bounces = 32
scene.cycles.transmission_bounces = 32
scene.cycles.transparent_max_bounces = 32
scene.cycles.diffuse_bounces = 4
scene.cycles.glossy_bounces = 8
scene.render.resolution_x = ref["camera"]["width"]
scene.render.resolution_y = ref["camera"]["height"]
scene.render.resolution_percentage = 100
scene.view_settings.view_transform = "Standard"
scene.view_settings.look = "None"
scene.view_settings.exposure = 0.0
scene.view_settings.gamma = 1.0
scene.display_settings.display_device = "sRGB"
scene.render.image_settings.file_format = "PNG"
scene.render.image_settings.color_mode = "RGBA"
scene.render.image_settings.color_depth = "8"
scene.cycles_curves.shape = "THICK"
scene.cycles_curves.subdivisions = 2


def skin_material(name, m):
    mat = bpy.data.materials.new(name)
    mat.use_nodes = True
    nt = mat.node_tree
    bsdf = nt.nodes["Principled BSDF"]
    bsdf.inputs["Roughness"].default_value = m["roughness"]
    bsdf.inputs["Specular"].default_value = 0.5
    colour = nt.nodes.new("ShaderNodeRGB")
    colour.outputs[0].default_value = (*m["base_color"], 1.0)
    out = colour.outputs[0]

    def times(socket):
        mul = nt.nodes.new("ShaderNodeMixRGB")
        mul.blend_type = "MULTIPLY"
        mul.inputs["Fac"].default_value = 1.0
        nt.links.new(out, mul.inputs["Color1"])
        nt.links.new(socket, mul.inputs["Color2"])
        return mul.outputs["Color"]

    if m.get("base_color_map"):
        img = bpy.data.images.load(os.path.abspath(os.path.join(folder, m["base_color_map"])))
        img.colorspace_settings.name = "sRGB"
        tex = nt.nodes.new("ShaderNodeTexImage")
        tex.image = img
        tex.interpolation = "Linear"
        out = times(tex.outputs["Color"])
    if m.get("colors"):
        attr = nt.nodes.new("ShaderNodeAttribute")
        attr.attribute_name = "pelage_color"
        out = times(attr.outputs["Color"])
    nt.links.new(out, bsdf.inputs["Base Color"])
    return mat


def add_mesh(m):
    pos = array(m["positions"])
    nrm = array(m["normals"])
    idx = array(m["indices"], np.uint32).astype(np.int32)
    tris = idx.size // 3
    me = bpy.data.meshes.new(m["name"])
    me.vertices.add(len(pos))
    me.vertices.foreach_set("co", pos.ravel())
    me.loops.add(idx.size)
    me.loops.foreach_set("vertex_index", idx)
    me.polygons.add(tris)
    me.polygons.foreach_set("loop_start", np.arange(0, idx.size, 3, dtype=np.int32))
    me.polygons.foreach_set("loop_total", np.full(tris, 3, dtype=np.int32))
    me.polygons.foreach_set("use_smooth", np.ones(tris, dtype=bool))
    if m.get("uvs"):
        uv = array(m["uvs"]).copy()
        uv[:, 1] = 1.0 - uv[:, 1]  # glTF's v runs down the image, Blender's up
        layer = me.uv_layers.new(name="UVMap")
        layer.data.foreach_set("uv", uv[idx].ravel())
    if m.get("colors"):
        c = array(m["colors"])
        attr = me.attributes.new("pelage_color", "FLOAT_COLOR", "POINT")
        attr.data.foreach_set("color", np.hstack([c, np.ones((len(c), 1), np.float32)]).ravel())
    me.update()
    me.validate()
    me.use_auto_smooth = True
    me.normals_split_custom_set_from_vertices(nrm)
    obj = bpy.data.objects.new(m["name"], me)
    me.materials.append(skin_material(m["name"], m))
    scene.collection.objects.link(obj)
    return obj


for m in ref["meshes"]:
    add_mesh(m)
if ref.get("ground"):
    add_mesh(ref["ground"])

# The hairs: a mesh of polylines, turned into curves with their radii by geometry nodes.
h = ref["hair"]
per = h["points_per_curve"]
hp = array(h["positions"])
hc = array(h["colors"])
hr = array(h["radii"])
curves = h["curves"]
hair_mesh = bpy.data.meshes.new("hair")
hair_mesh.vertices.add(len(hp))
hair_mesh.vertices.foreach_set("co", hp.ravel())
starts = (np.arange(curves, dtype=np.int64) * per)[:, None] + np.arange(per - 1, dtype=np.int64)[None, :]
edges = np.stack([starts.ravel(), starts.ravel() + 1], axis=1).astype(np.int32)
hair_mesh.edges.add(len(edges))
hair_mesh.edges.foreach_set("vertices", edges.ravel())
col = hair_mesh.attributes.new("pelage_color", "FLOAT_COLOR", "POINT")
col.data.foreach_set("color", np.hstack([hc, np.ones((len(hc), 1), np.float32)]).ravel())
rad = hair_mesh.attributes.new("pelage_radius", "FLOAT", "POINT")
rad.data.foreach_set("value", hr)
hair_mesh.update()

hair_mat = bpy.data.materials.new("hair")
hair_mat.use_nodes = True
nt = hair_mat.node_tree
for n in list(nt.nodes):
    if n.type != "OUTPUT_MATERIAL":
        nt.nodes.remove(n)
attr = nt.nodes.new("ShaderNodeAttribute")
attr.attribute_name = "pelage_color"
if opts["--hair-model"] == "principled":
    hb = nt.nodes.new("ShaderNodeBsdfHairPrincipled")
    hb.parametrization = "COLOR"
    hb.inputs["Roughness"].default_value = h["roughness"]
    hb.inputs["Radial Roughness"].default_value = h["roughness"]
    hb.inputs["Coat"].default_value = 0.0
    hb.inputs["IOR"].default_value = 1.55
    hb.inputs["Offset"].default_value = math.radians(2.0)
    nt.links.new(attr.outputs["Color"], hb.inputs["Color"])
elif opts["--hair-model"] == "flat":
    # Each hair's colour as it is, unlit: for checking what the hairs carry.
    hb = nt.nodes.new("ShaderNodeEmission")
    nt.links.new(attr.outputs["Color"], hb.inputs["Color"])
else:
    hb = nt.nodes.new("ShaderNodeBsdfDiffuse")
    nt.links.new(attr.outputs["Color"], hb.inputs["Color"])
nt.links.new(hb.outputs[0], nt.nodes["Material Output"].inputs["Surface"])

# The polylines' mesh (loose edges: Cycles draws nothing of it) is read by a hair curves
# object's node group, whose curves Cycles renders as hair (curves a mesh object's node group
# makes are drawn as a mesh, that is not at all).
lines = bpy.data.objects.new("hair lines", hair_mesh)
scene.collection.objects.link(lines)
ng = bpy.data.node_groups.new("pelage hair", "GeometryNodeTree")
ng.inputs.new("NodeSocketGeometry", "Geometry")
ng.outputs.new("NodeSocketGeometry", "Geometry")
gin = ng.nodes.new("NodeGroupInput")
gout = ng.nodes.new("NodeGroupOutput")
info = ng.nodes.new("GeometryNodeObjectInfo")
info.transform_space = "ORIGINAL"
info.inputs["Object"].default_value = lines
to_curve = ng.nodes.new("GeometryNodeMeshToCurve")
set_radius = ng.nodes.new("GeometryNodeSetCurveRadius")
named = ng.nodes.new("GeometryNodeInputNamedAttribute")
named.data_type = "FLOAT"
named.inputs["Name"].default_value = "pelage_radius"
set_mat = ng.nodes.new("GeometryNodeSetMaterial")
set_mat.inputs["Material"].default_value = hair_mat
ng.links.new(info.outputs["Geometry"], to_curve.inputs["Mesh"])
ng.links.new(to_curve.outputs["Curve"], set_radius.inputs["Curve"])
# The Named Attribute node has an output per data type, all called "Attribute": the float one.
float_out = next(o for o in named.outputs if o.enabled and o.type == "VALUE")
ng.links.new(float_out, set_radius.inputs["Radius"])
ng.links.new(set_radius.outputs["Curve"], set_mat.inputs["Geometry"])
ng.links.new(set_mat.outputs["Geometry"], gout.inputs["Geometry"])
hair_curves = bpy.data.hair_curves.new("hair")
hair_curves.materials.append(hair_mat)
hair_obj = bpy.data.objects.new("hair", hair_curves)
mod = hair_obj.modifiers.new("pelage hair", "NODES")
mod.node_group = ng
if opts["--hair"] == "on":
    scene.collection.objects.link(hair_obj)
else:
    # The bare skin (for checking the light's units against pelage's bare frame).
    scene.collection.objects.unlink(lines)

# The camera: pelage's look-at (Blender's camera looks down its -Z with +Y up).
c = ref["camera"]
eye, target, up = Vector(c["eye"]), Vector(c["target"]), Vector(c["up"])
forward = (target - eye).normalized()
right = forward.cross(up).normalized()
cam_up = right.cross(forward)
cam_data = bpy.data.cameras.new("camera")
cam_data.sensor_fit = "VERTICAL"
cam_data.angle_y = math.radians(c["yfov_degrees"])
dist = (target - eye).length
cam_data.clip_start = max(dist * 1e-3, 1e-4)
cam_data.clip_end = dist * 100.0
cam = bpy.data.objects.new("camera", cam_data)
cam.matrix_world = Matrix((
    (right.x, cam_up.x, -forward.x, eye.x),
    (right.y, cam_up.y, -forward.y, eye.y),
    (right.z, cam_up.z, -forward.z, eye.z),
    (0.0, 0.0, 0.0, 1.0),
))
scene.collection.objects.link(cam)
scene.camera = cam

# The key light: a sun (it shines along its -Z: its +Z points toward the light).
light = ref["light"]
sun_data = bpy.data.lights.new("sun", "SUN")
sun_data.energy = light["sun_strength"]
sun_data.color = light["sun_color"]
sun_data.angle = math.radians(1.0)
sun = bpy.data.objects.new("sun", sun_data)
sun.rotation_mode = "QUATERNION"
sun.rotation_quaternion = Vector((0.0, 0.0, 1.0)).rotation_difference(Vector(light["toward"]))
scene.collection.objects.link(sun)

# The world: sky and ground colour by the direction's Y, (g + s) / 2 + 3/4 (s - g) y, whose
# cosine-weighted mean over a hemisphere about n is pelage's mix(g, s, 0.5 + 0.5 n.y); camera
# rays see pelage's background.
amb = ref["ambient"]
sky, gnd, bg = np.array(amb["sky"]), np.array(amb["ground"]), amb["background"]
world = bpy.data.worlds.new("world")
world.use_nodes = True
scene.world = world
wt = world.node_tree
back = wt.nodes["Background"]
coord = wt.nodes.new("ShaderNodeTexCoord")
sep = wt.nodes.new("ShaderNodeSeparateXYZ")
wt.links.new(coord.outputs["Generated"], sep.inputs["Vector"])
combine = wt.nodes.new("ShaderNodeCombineXYZ")
for axis in "XYZ":
    wt.links.new(sep.outputs["Y"], combine.inputs[axis])
madd = wt.nodes.new("ShaderNodeVectorMath")
madd.operation = "MULTIPLY_ADD"
wt.links.new(combine.outputs["Vector"], madd.inputs[0])
madd.inputs[1].default_value = tuple(0.75 * (sky - gnd))
madd.inputs[2].default_value = tuple(0.5 * (sky + gnd))
path_node = wt.nodes.new("ShaderNodeLightPath")
mix = wt.nodes.new("ShaderNodeMixRGB")
wt.links.new(path_node.outputs["Is Camera Ray"], mix.inputs["Fac"])
wt.links.new(madd.outputs["Vector"], mix.inputs["Color1"])
mix.inputs["Color2"].default_value = (*bg, 1.0)
wt.links.new(mix.outputs["Color"], back.inputs["Color"])
back.inputs["Strength"].default_value = 1.0

if opts["--blend"]:
    bpy.ops.wm.save_as_mainfile(filepath=os.path.abspath(opts["--blend"]))

# What Blender made of it: the hair object's evaluated curves (what Cycles draws as hair).
depsgraph = bpy.context.evaluated_depsgraph_get()
evaluated = hair_obj.evaluated_get(depsgraph)
hair_curves_made = len(evaluated.data.curves) if opts["--hair"] == "on" and hasattr(evaluated.data, "curves") else 0
colour_attr = evaluated.data.attributes.get("pelage_color") if hasattr(evaluated.data, "attributes") else None
scene.render.filepath = out
start = time.time()
bpy.ops.render.render(write_still=True)
seconds = time.time() - start
report = {
    "out": out,
    "curves": curves,
    "points": int(len(hp)),
    "meshes": len(ref["meshes"]),
    "ground": bool(ref.get("ground")),
    "objects": sorted(o.name for o in scene.objects),
    "hair_curves_made": hair_curves_made,
    "hair_colour_on_curves": colour_attr is not None,
    "samples": samples,
    "render_seconds": round(seconds, 2),
    "hair_colour_mean": [round(float(x), 4) for x in hc.mean(axis=0)] if len(hc) else [0, 0, 0],
}
print("PELAGE_CYCLES " + json.dumps(report))
