# Takes a USD BasisCurves file (pelage's hair export, or scripts/blender-groom-usd's asset)
# into Blender: reads it with Pixar's USD (usd-core) inside Blender and builds one Curve object
# of poly splines per BasisCurves prim (a point's radius is half its width), to show that a file
# pelage writes can be taken into Blender.
#
#   PATH=<PATH without pyenv> PELAGE_PYUSD=$(scripts/usd-python) \
#     blender -b --factory-startup --python-exit-code 1 --python scripts/blender_curves_in.py \
#     -- FILE.usda|FILE.usdc OUT.json [--render OUT.png]
#
# Each prim's points go through its local-to-world transform, then a Y-up stage is turned to
# Blender's Z up with (x, y, z) -> (x, -z, y) (a Z-up stage is taken as it is) and scaled by
# metersPerUnit (Blender's unit is the metre). Every curve becomes a poly spline of its points,
# whatever its type (linear, or the control points of a cubic). Writes OUT.json and prints
# `PELAGE_BLENDER_CURVES {json}`: the splines and points Blender holds, read back from the Curve
# data, and their bounds in Blender's space. --render OUT.png: a 256x256 Workbench picture.
import bpy, json, math, os, sys, time
import numpy as np
from mathutils import Vector

USAGE = ("usage: blender -b --factory-startup --python scripts/blender_curves_in.py -- "
         "FILE.usda|FILE.usdc OUT.json [--render OUT.png]")


def fail(msg):
    print(f"blender_curves_in: {msg}", file=sys.stderr)
    sys.exit(1)


argv = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
if len(argv) not in (2, 4) or (len(argv) == 4 and argv[2] != "--render"):
    fail(USAGE)
src, out_json = argv[0], argv[1]
out_png = argv[3] if len(argv) == 4 else None
t0 = time.time()

sys.path.insert(0, os.environ.get("PELAGE_PYUSD") or os.path.join(
    os.path.dirname(os.path.abspath(__file__)), "..", "out", "pyusd"))
try:
    from pxr import Tf, Usd, UsdGeom
except ImportError as e:
    fail(f"cannot import pxr ({e}): run scripts/usd-python and pass PELAGE_PYUSD")

if not os.path.isfile(src):
    fail(f"{src}: no such file")
try:
    stage = Usd.Stage.Open(src)
except Tf.ErrorException as e:
    fail(f"{src}: USD could not open it: {str(e).strip()}")
if stage is None:
    fail(f"{src}: USD could not open it")
up = UsdGeom.GetStageUpAxis(stage)
mpu = UsdGeom.GetStageMetersPerUnit(stage)

bpy.ops.wm.read_factory_settings(use_empty=True)
scene = bpy.context.scene
xf_cache = UsdGeom.XformCache(Usd.TimeCode.Default())
objects = []
for prim in stage.Traverse():
    if not prim.IsA(UsdGeom.BasisCurves):
        continue
    c = UsdGeom.BasisCurves(prim)
    counts = np.array(c.GetCurveVertexCountsAttr().Get() or [], dtype=np.int64)
    pts = np.array(c.GetPointsAttr().Get() or [], dtype=np.float64).reshape(-1, 3)
    if counts.sum() != len(pts):
        fail(f"{prim.GetPath()}: curveVertexCounts sum to {counts.sum()}, points are {len(pts)}")
    m = np.array(xf_cache.GetLocalToWorldTransform(prim))  # row vectors: p' = p @ m
    pts = pts @ m[:3, :3] + m[3, :3]
    if up == UsdGeom.Tokens.y:
        pts = np.stack([pts[:, 0], -pts[:, 2], pts[:, 1]], axis=1)
    pts *= mpu
    widths = np.array(c.GetWidthsAttr().Get() or [], dtype=np.float64) * mpu
    interp = c.GetWidthsInterpolation()
    if len(widths) == len(pts):
        radius = widths / 2
    elif len(widths) == len(counts):  # uniform: one per curve
        radius = np.repeat(widths, counts) / 2
    elif len(widths) >= 1:
        radius = np.full(len(pts), widths[0] / 2)
    else:
        radius = np.full(len(pts), 0.0)
    cd = bpy.data.curves.new(prim.GetName(), "CURVE")
    cd.dimensions = "3D"
    start = 0
    for n in counts:
        sp = cd.splines.new("POLY")
        sp.points.add(int(n) - 1)
        co = np.ones((n, 4))
        co[:, :3] = pts[start:start + n]
        sp.points.foreach_set("co", co.ravel())
        sp.points.foreach_set("radius", radius[start:start + n])
        start += n
    ob = bpy.data.objects.new(prim.GetName(), cd)
    scene.collection.objects.link(ob)
    colors = UsdGeom.PrimvarsAPI(prim).GetPrimvar("displayColor")
    col = colors.Get() if colors and colors.HasValue() else None
    objects.append((ob, str(prim.GetPath()), str(interp), tuple(col[0]) if col else None))
if not objects:
    fail(f"{src}: no BasisCurves prim")

# Read back what Blender holds.
splines = points = 0
all_co = []
for ob, _path, _interp, _col in objects:
    for sp in ob.data.splines:
        co = np.zeros(len(sp.points) * 4)
        sp.points.foreach_get("co", co)
        all_co.append(co.reshape(-1, 4)[:, :3])
        splines += 1
        points += len(sp.points)
all_co = np.concatenate(all_co)
lo, hi = all_co.min(0), all_co.max(0)

if out_png:
    scene.render.engine = "BLENDER_WORKBENCH"
    scene.render.resolution_x = scene.render.resolution_y = 256
    scene.render.resolution_percentage = 100
    scene.display.shading.light = "STUDIO"
    scene.display.shading.color_type = "MATERIAL"
    scene.display.render_aa = "8"
    scene.world = bpy.data.worlds.new("pelage")
    scene.world.color = (0.18, 0.2, 0.24)
    for ob, _path, _interp, col in objects:
        ob.data.bevel_depth = 1.0  # times each point's radius
        ob.data.bevel_resolution = 0
        mat = bpy.data.materials.new("hair")
        mat.diffuse_color = (*(col or (0.8, 0.6, 0.4)), 1.0)
        ob.data.materials.append(mat)
    center = (lo + hi) / 2
    radius = max(np.linalg.norm(hi - lo) / 2, 1e-6)
    view = np.array([1.0, -1.1, 0.6])
    view /= np.linalg.norm(view)
    cam_data = bpy.data.cameras.new("camera")
    cam_data.lens_unit = "FOV"
    cam_data.angle = math.radians(35)
    dist = 0.85 * radius / math.sin(cam_data.angle / 2)
    cam_data.clip_start, cam_data.clip_end = dist * 1e-3, dist * 4
    cam = bpy.data.objects.new("camera", cam_data)
    scene.collection.objects.link(cam)
    cam.location = Vector(center + view * dist)
    cam.rotation_euler = Vector(-view).to_track_quat("-Z", "Y").to_euler()
    scene.camera = cam
    scene.render.filepath = os.path.abspath(out_png)
    scene.render.image_settings.file_format = "PNG"
    bpy.ops.render.render(write_still=True)
    if not os.path.isfile(out_png):
        fail(f"{out_png}: the render wrote no picture")

report = {
    "file": src, "up_axis": str(up), "meters_per_unit": mpu,
    "objects": [{"name": ob.name, "prim": path, "splines": len(ob.data.splines),
                 "widths_interpolation": interp} for ob, path, interp, _c in objects],
    "splines": splines, "points": points,
    "bounds_blender": [[float(x) for x in lo], [float(x) for x in hi]],
    "seconds": round(time.time() - t0, 2),
}
with open(out_json, "w") as f:
    json.dump(report, f, indent=1)
print("PELAGE_BLENDER_CURVES " + json.dumps(report))
