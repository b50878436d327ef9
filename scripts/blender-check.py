# Opens a glTF file in Blender (headless) and prints what came in, as one JSON line after
# "PELAGE_BLENDER ": each object's type, a mesh's vertex, edge and face counts and material
# slots and UV maps, an armature's bones, a camera's vertical field of view, a light's type, and under
# "_actions" the animation clips. Usage: blender -b --factory-startup --python
# scripts/blender-check.py -- FILE.glb
import bpy, sys, json
import numpy
if not hasattr(numpy, "bool"):
    numpy.bool = bool  # Debian 12 Blender 3.4 glTF add-on predates numpy 1.24
path = sys.argv[sys.argv.index("--") + 1]
bpy.ops.wm.read_factory_settings(use_empty=True)
bpy.ops.import_scene.gltf(filepath=path)
out = {}
for o in bpy.data.objects:
    d = {"type": o.type}
    if o.type == "MESH":
        d["vertices"] = len(o.data.vertices); d["edges"] = len(o.data.edges); d["faces"] = len(o.data.polygons)
        d["materials"] = len(o.data.materials)
        d["uv_maps"] = len(o.data.uv_layers)
    if o.type == "ARMATURE":
        d["bones"] = len(o.data.bones)
    if o.type == "CAMERA":
        d["fov"] = o.data.angle_y
    if o.type == "LIGHT":
        d["light"] = o.data.type
    out[o.name] = d
out["_actions"] = {"type": "ACTIONS", "names": sorted(a.name for a in bpy.data.actions)}
print("PELAGE_BLENDER " + json.dumps(out))
