# Reads a USD file with Pixar's USD (usd-core) and prints, as JSON, what a test needs to check
# that it holds the curves it was written with: the stage's upAxis and metersPerUnit, and for
# every BasisCurves prim its path, type, basis, wrap, curve and point counts, widths (count,
# interpolation, min, max), world-space bounds (the points after the prim's local-to-world
# transform, at the default time; the authored extent beside them, which includes the widths)
# and each authored primvar's name, type, interpolation, element size and element count.
#
#   PYTHONPATH=$(scripts/usd-python) python3 scripts/usd_readback.py FILE.usda|FILE.usdc
#
# Exits 1 with a message on stderr when the file does not open or holds no BasisCurves.
import json
import os
import sys

if len(sys.argv) != 2:
    sys.exit("usage: python3 scripts/usd_readback.py FILE.usda|FILE.usdc")
path = sys.argv[1]
try:
    from pxr import Tf, Usd, UsdGeom
except ImportError as e:
    here = os.path.dirname(os.path.abspath(__file__))
    sys.path.insert(0, os.path.join(here, "..", "out", "pyusd"))
    try:
        from pxr import Tf, Usd, UsdGeom
    except ImportError:
        sys.exit(f"usd_readback: cannot import pxr ({e}): run PYTHONPATH=$(scripts/usd-python) ...")

if not os.path.isfile(path):
    sys.exit(f"usd_readback: {path}: no such file")
try:
    stage = Usd.Stage.Open(path)
except Tf.ErrorException as e:
    sys.exit(f"usd_readback: {path}: USD could not open it: {str(e).strip()}")
if stage is None:
    sys.exit(f"usd_readback: {path}: USD could not open it")


def bounds(points):
    if not points:
        return None
    lo = [min(p[k] for p in points) for k in range(3)]
    hi = [max(p[k] for p in points) for k in range(3)]
    return [lo, hi]


time = Usd.TimeCode.Default()
xf_cache = UsdGeom.XformCache(time)
curves_out = []
for prim in stage.Traverse():
    if not prim.IsA(UsdGeom.BasisCurves):
        continue
    c = UsdGeom.BasisCurves(prim)
    counts = c.GetCurveVertexCountsAttr().Get(time) or []
    points = c.GetPointsAttr().Get(time) or []
    widths = c.GetWidthsAttr().Get(time) or []
    m = xf_cache.GetLocalToWorldTransform(prim)
    world = [m.Transform(p) for p in points]
    primvars = []
    for pv in UsdGeom.PrimvarsAPI(prim).GetAuthoredPrimvars():
        value = pv.Get(time)
        primvars.append({
            "name": str(pv.GetPrimvarName()),
            "type": str(pv.GetTypeName()),
            "interpolation": str(pv.GetInterpolation()),
            "element_size": pv.GetElementSize(),
            "count": None if value is None else (len(value) if hasattr(value, "__len__") else 1),
            "indexed": pv.IsIndexed(),
        })
    curves_out.append({
        "path": str(prim.GetPath()),
        "type": str(c.GetTypeAttr().Get(time)),
        "basis": str(c.GetBasisAttr().Get(time)),
        "basis_authored": c.GetBasisAttr().HasAuthoredValue(),
        "wrap": str(c.GetWrapAttr().Get(time)),
        "curves": len(counts),
        "points": len(points),
        "vertex_count_sum": int(sum(counts)),
        "widths": len(widths),
        "widths_interpolation": str(c.GetWidthsInterpolation()),
        "width_min": float(min(widths)) if widths else None,
        "width_max": float(max(widths)) if widths else None,
        "bounds_world": bounds(world),
        "extent": [list(e) for e in c.GetExtentAttr().Get(time)] if c.GetExtentAttr().HasAuthoredValue() else None,
        "primvars": sorted(primvars, key=lambda p: p["name"]),
    })

report = {
    "file": path,
    "bytes": os.path.getsize(path),
    "default_prim": str(stage.GetDefaultPrim().GetPath()) if stage.GetDefaultPrim() else None,
    "up_axis": str(UsdGeom.GetStageUpAxis(stage)),
    "meters_per_unit": UsdGeom.GetStageMetersPerUnit(stage),
    "up_axis_authored": stage.HasAuthoredMetadata("upAxis"),
    "meters_per_unit_authored": stage.HasAuthoredMetadata("metersPerUnit"),
    "basis_curves": curves_out,
}
print(json.dumps(report, indent=1))
if not curves_out:
    sys.exit(f"usd_readback: {path}: no BasisCurves prim")
