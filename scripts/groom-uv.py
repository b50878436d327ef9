# Adds a groom UV set to a glTF character in Blender (headless): every mesh gets a second UV map,
# "groom", unwrapped with Smart UV Project so that no two islands share texels (mirrored halves
# apart), and the file is written again as .glb, where the map is TEXCOORD_1. Then
# `pelage groom OUT.glb --tex-coord 1 ...` grooms each side on its own. The first UV map (the
# textures') is kept as it was.
# Usage: blender -b --factory-startup --python scripts/groom-uv.py -- IN.glb OUT.glb
import bpy, sys
import numpy
if not hasattr(numpy, "bool"):
    numpy.bool = bool  # Debian 12 Blender 3.4 glTF add-on predates numpy 1.24
args = sys.argv[sys.argv.index("--") + 1:]
if len(args) != 2:
    sys.exit("usage: blender -b --factory-startup --python scripts/groom-uv.py -- IN.glb OUT.glb")
src, dst = args
bpy.ops.wm.read_factory_settings(use_empty=True)
bpy.ops.import_scene.gltf(filepath=src)
meshes = [o for o in bpy.data.objects if o.type == "MESH"]
if not meshes:
    sys.exit(f"{src}: no mesh to unwrap")
for o in meshes:
    uv = o.data.uv_layers.new(name="groom")
    if uv is None:
        sys.exit(f"{src}: mesh {o.name} has no room for another UV map")
    o.data.uv_layers.active = uv
    bpy.ops.object.select_all(action="DESELECT")
    o.select_set(True)
    bpy.context.view_layer.objects.active = o
    bpy.ops.object.mode_set(mode="EDIT")
    bpy.ops.mesh.select_all(action="SELECT")
    bpy.ops.uv.smart_project(angle_limit=1.15, island_margin=0.02)
    bpy.ops.object.mode_set(mode="OBJECT")
    # Export the first map as TEXCOORD_0 as before: the active render map stays the original.
    o.data.uv_layers[0].active_render = True
bpy.ops.export_scene.gltf(filepath=dst, export_format="GLB")
print(f"PELAGE_GROOM_UV {dst}: a groom UV map on {len(meshes)} mesh(es)")
