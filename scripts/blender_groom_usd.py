# Makes a combed test groom in Blender and writes its hair as a USD BasisCurves stage (Pixar's
# usd-core, see scripts/usd-python), for pelage's USD groom import to be checked against.
#
#   scripts/blender-groom-usd sphere|fox OUT.usda|OUT.usdc [--truth OUT.json] [--hairs N]
#                             [--fox PATH] [--render OUT.png]
#
# In Blender (headless): the model (sphere: a smooth UV sphere of radius 1 at the origin, with
# its UV map; fox: the Khronos Fox through Blender's glTF importer, in its rest pose), a hair
# particle system of N hairs (2000 sphere, 3000 fox) of 6 keys spread over the surface, then
# every hair COMBED by this script (ParticleHairKey.co_object_set on the evaluated particles,
# committed by a particle edit mode round trip), straight, along a fixed rule of its root:
#   sphere: laid toward the south pole (glTF -Y projected into the tangent plane) at 60 degrees
#           from the normal, length 0.15 * (1 + 0.5 * y_root);
#   fox:    laid toward the tail (the glTF axis from the head joint to the tail's tip, -Z for
#           the Khronos Fox) at 50 degrees from the normal, length 0.06 * the rest bounding
#           box's diagonal, half that on the legs (group 1: below 35% of the height, in front
#           of the tail).
# The normal is pelage's: the welded, area-weighted smooth normal interpolated at the root.
# Then the hair is READ BACK from Blender's evaluated particles (not from the rule) and
# written, in Blender's own frame (Z up, metersPerUnit 1), as one linear BasisCurves prim with
# Unreal's groom attribute names as primvars. A reader turns it to glTF's Y up with
# (x, y, z) -> (x, z, -y), which is the inverse of the glTF importer's (x, y, z) -> (x, -z, y).
#
# --truth OUT.json: per hair the root (glTF axes), the rule's unit direction (glTF axes) and
# length, the normal used and the group. --render OUT.png: a 256x256 Workbench picture of the
# combed groom from a 3/4 view. Prints one line `PELAGE_GROOM_USD {json}`.
#
# Blender 3.4 places the Fox's roots the same way every run, but not the sphere's (its hair
# distribution on the UV sphere varies run to run whatever the seed, thread count or
# triangulation): a test reads the truth written with the asset, never a rerun.
import bpy, bmesh, json, math, os, struct, sys, time
import warnings
import numpy
from mathutils import Matrix, Vector
from mathutils.bvhtree import BVHTree
from mathutils.geometry import barycentric_transform

with warnings.catch_warnings():
    warnings.simplefilter("ignore", FutureWarning)
    old_numpy = not hasattr(numpy, "bool")
if old_numpy:
    numpy.bool = bool  # Debian 12 Blender 3.4 glTF add-on predates numpy 1.24
np = numpy

USAGE = ("usage: blender -b --factory-startup --python scripts/blender_groom_usd.py -- "
         "sphere|fox OUT.usda|OUT.usdc [--truth OUT.json] [--hairs N] [--fox PATH] "
         "[--render OUT.png]")
KEYS = 6  # points per hair (hair_step 5)


def fail(msg):
    print(f"blender_groom_usd: {msg}", file=sys.stderr)
    sys.exit(1)


def parse_args():
    argv = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
    if len(argv) < 2 or argv[0] not in ("sphere", "fox"):
        fail(USAGE)
    here = os.path.dirname(os.path.abspath(__file__))
    opts = {"model": argv[0], "out": argv[1], "truth": None, "hairs": None, "render": None,
            "fox": os.path.join(here, "..", "..", "shared", "assets", "gltf", "Fox", "Fox.glb")}
    rest = argv[2:]
    while rest:
        flag = rest.pop(0)
        if flag not in ("--truth", "--hairs", "--fox", "--render") or not rest:
            fail(f"{flag}: unknown flag or missing value\n{USAGE}")
        opts[flag[2:]] = rest.pop(0)
    if not opts["out"].endswith((".usda", ".usdc", ".usd")):
        fail(f"{opts['out']}: the output must end in .usda or .usdc")
    opts["hairs"] = int(opts["hairs"] or (2000 if opts["model"] == "sphere" else 3000))
    if opts["hairs"] < 1:
        fail("--hairs must be at least 1")
    return opts


def import_pxr():
    # Blender ignores PYTHONPATH unless told to: the wrapper passes usd-core's folder here.
    path = os.environ.get("PELAGE_PYUSD") or os.path.join(
        os.path.dirname(os.path.abspath(__file__)), "..", "out", "pyusd")
    sys.path.insert(0, path)
    try:
        from pxr import Gf, Sdf, Usd, UsdGeom, Vt  # noqa: F401
    except ImportError as e:
        fail(f"cannot import pxr from {path} ({e}): run scripts/usd-python")
    return Gf, Sdf, Usd, UsdGeom, Vt


# glTF (Y up) <-> Blender (Z up): the importer maps glTF (x, y, z) to Blender (x, -z, y).
def to_gltf(v):
    return np.stack([v[..., 0], v[..., 2], -v[..., 1]], axis=-1)


def to_blender(v):
    return np.stack([v[..., 0], -v[..., 2], v[..., 1]], axis=-1)


def read_glb_triangles(path):
    """The first mesh's triangles (positions, TEXCOORD_0) straight from the .glb, in glTF space,
    for checking where the roots land without going through Blender's importer. Node transforms
    are applied (the Fox is skinned: its rest pose is the bind pose, POSITION as stored)."""
    data = open(path, "rb").read()
    jlen = struct.unpack("<I", data[12:16])[0]
    gltf = json.loads(data[20:20 + jlen])
    b0 = 20 + jlen
    blob = data[b0 + 8:b0 + 8 + struct.unpack("<I", data[b0:b0 + 4])[0]]

    def accessor(i):
        a = gltf["accessors"][i]
        view = gltf["bufferViews"][a["bufferView"]]
        n = {"SCALAR": 1, "VEC2": 2, "VEC3": 3, "VEC4": 4}[a["type"]]
        dt = np.dtype({5126: "<f4", 5125: "<u4", 5123: "<u2", 5121: "u1"}[a["componentType"]])
        stride = view.get("byteStride") or dt.itemsize * n
        off = view.get("byteOffset", 0) + a.get("byteOffset", 0)
        raw = np.frombuffer(blob, np.uint8, stride * (a["count"] - 1) + dt.itemsize * n, off)
        rows = np.lib.stride_tricks.as_strided(raw, (a["count"], dt.itemsize * n), (stride, 1))
        return rows.copy().view(dt).reshape(a["count"], n).astype(np.float64)

    prim = gltf["meshes"][0]["primitives"][0]
    pos = accessor(prim["attributes"]["POSITION"])
    uv = accessor(prim["attributes"]["TEXCOORD_0"]) if "TEXCOORD_0" in prim["attributes"] else None
    idx = (accessor(prim["indices"])[:, 0].astype(np.int64) if "indices" in prim
           else np.arange(len(pos)))
    return pos[idx].reshape(-1, 3, 3), None if uv is None else uv[idx].reshape(-1, 3, 2)


def nearest_on(tris, points, uvs=None):
    """Distance from each point to a triangle soup, and the UV interpolated there."""
    verts = tris.reshape(-1, 3)
    tree = BVHTree.FromPolygons(verts.tolist(), np.arange(len(verts)).reshape(-1, 3).tolist(),
                                epsilon=0.0)
    dist, uv_at = np.zeros(len(points)), np.zeros((len(points), 2))
    for i, p in enumerate(points):
        loc, _n, t, d = tree.find_nearest(Vector(p))
        dist[i] = d
        if uvs is not None:
            a, b, c = (Vector(x) for x in tris[t])
            w = barycentric_transform(loc, a, b, c, Vector((1, 0, 0)), Vector((0, 1, 0)),
                                      Vector((0, 0, 1)))
            uv_at[i] = w[0] * uvs[t][0] + w[1] * uvs[t][1] + w[2] * uvs[t][2]
    return dist, uv_at


def mesh_arrays(obj_eval):
    """World-space positions, loop triangles and first-map UVs (glTF's V) of an evaluated mesh."""
    me = obj_eval.data
    me.calc_loop_triangles()
    mw = np.array(obj_eval.matrix_world)
    co = np.zeros(len(me.vertices) * 3)
    me.vertices.foreach_get("co", co)
    co = co.reshape(-1, 3) @ mw[:3, :3].T + mw[:3, 3]
    tris = np.zeros(len(me.loop_triangles) * 3, dtype=np.int64)
    me.loop_triangles.foreach_get("vertices", tris)
    loops = np.zeros(len(me.loop_triangles) * 3, dtype=np.int64)
    me.loop_triangles.foreach_get("loops", loops)
    uv = np.zeros(len(me.loops) * 2)
    me.uv_layers[0].data.foreach_get("uv", uv)
    uv = uv.reshape(-1, 2)[loops].reshape(-1, 3, 2)
    uv[..., 1] = 1.0 - uv[..., 1]
    return co, tris.reshape(-1, 3), uv


def welded_normals(co, tris):
    """pelage's welded_normals: each vertex gets the area-weighted sum of the face normals
    around its position, whatever flat-shading or UV splits the mesh has."""
    scale = max(np.abs(co).max(), 1e-9)
    _, weld = np.unique(np.round(co / (scale * 1e-6)).astype(np.int64), axis=0,
                        return_inverse=True)
    weld = weld.ravel()
    a, b, c = co[tris[:, 0]], co[tris[:, 1]], co[tris[:, 2]]
    fn = np.cross(b - a, c - a)
    acc = np.zeros((weld.max() + 1, 3))
    for k in range(3):
        np.add.at(acc, weld[tris[:, k]], fn)
    n = acc[weld]
    return n / np.maximum(np.linalg.norm(n, axis=1, keepdims=True), 1e-20)


def root_normals(co, tris, vnormals, roots):
    tree = BVHTree.FromPolygons(co.tolist(), tris.tolist(), epsilon=0.0)
    out = np.zeros((len(roots), 3))
    for i, r in enumerate(roots):
        loc, fnorm, t, _d = tree.find_nearest(Vector(r))
        a, b, c = (Vector(co[j]) for j in tris[t])
        w = barycentric_transform(loc, a, b, c, Vector((1, 0, 0)), Vector((0, 1, 0)),
                                  Vector((0, 0, 1)))
        n = sum(w[k] * vnormals[tris[t][k]] for k in range(3))
        ln = np.linalg.norm(n)
        out[i] = n / ln if ln > 1e-12 else np.array(fnorm)
    return out


def lay(normals, along, angle_deg, fallback):
    """Unit directions at angle_deg from each normal, toward `along` projected into the
    tangent plane (or `fallback` projected, where `along` is nearly the normal)."""
    def project(v):
        t = v[None, :] - (normals @ v)[:, None] * normals
        return t, np.linalg.norm(t, axis=1)
    t, lt = project(along)
    tf, ltf = project(fallback)
    weak = lt < 1e-3
    t[weak], lt[weak] = tf[weak], ltf[weak]
    t /= np.maximum(lt, 1e-20)[:, None]
    a = math.radians(angle_deg)
    d = math.cos(a) * normals + math.sin(a) * t
    return d / np.linalg.norm(d, axis=1, keepdims=True)


def make_sphere():
    bpy.ops.mesh.primitive_uv_sphere_add(segments=64, ring_count=32, radius=1.0)
    obj = bpy.context.active_object
    bpy.ops.object.shade_smooth()
    return obj, {"kind": "sphere", "source": "bpy.ops.mesh.primitive_uv_sphere_add(radius=1)"}


def make_fox(path):
    if not os.path.isfile(path):
        fail(f"{path}: no such glTF file (--fox PATH)")
    bpy.ops.import_scene.gltf(filepath=path)
    meshes = [o for o in bpy.data.objects if o.type == "MESH"]
    if not meshes:
        fail(f"{path}: no mesh")
    obj = meshes[0]
    info = {"kind": "fox", "source": os.path.abspath(path),
            "object_scale": list(obj.matrix_world.to_scale()),
            "matrix_world_is_identity": obj.matrix_world == Matrix.Identity(4)}
    # The rest pose: the importer gives the armature its first animation.
    for arm in (o for o in bpy.data.objects if o.type == "ARMATURE"):
        arm.data.pose_position = "REST"
        info["armature_scale"] = list(arm.matrix_world.to_scale())
        bones = {b.name: b for b in arm.data.bones}
        heads = [b for n, b in bones.items() if "head" in n.lower()]
        tails = [b for n, b in bones.items() if "tail" in n.lower()]
        if heads and tails:
            mw = arm.matrix_world
            head = np.array(mw @ heads[0].head_local)
            tip = max((np.array(mw @ b.tail_local) for b in tails),
                      key=lambda p: np.linalg.norm(p - head))
            info["head_joint"], info["tail_joints"] = heads[0].name, [b.name for b in tails]
            info["head_to_tail_raw_gltf"] = list(to_gltf(tip - head))
    return obj, info


def fox_axis(info):
    """The head-to-tail axis in glTF space: the joints' horizontal direction, snapped to the
    nearer of +-X, +-Z (the Khronos Fox: head at +Z, tail at -Z)."""
    raw = np.array(info.get("head_to_tail_raw_gltf", [0.0, 0.0, -1.0]))
    raw[1] = 0.0
    k = int(np.argmax(np.abs(raw)))
    axis = np.zeros(3)
    axis[k] = math.copysign(1.0, raw[k])
    return axis


def add_hair(obj, count, length):
    mod = obj.modifiers.new("pelage groom", "PARTICLE_SYSTEM")
    psys = mod.particle_system
    s = psys.settings
    s.type = "HAIR"
    s.count = count
    s.hair_step = KEYS - 1
    s.hair_length = length
    s.emit_from = "FACE"
    s.distribution = "RAND"  # "JIT" puts two hairs on one root on small faces
    s.use_even_distribution = True
    s.use_modifier_stack = True
    s.display_step = 3
    s.render_step = 3
    s.child_type = "NONE"
    psys.seed = 1
    return mod


def toggle_particle_edit(obj):
    bpy.ops.object.select_all(action="DESELECT")
    obj.select_set(True)
    bpy.context.view_layer.objects.active = obj
    bpy.ops.object.mode_set(mode="PARTICLE_EDIT")
    bpy.ops.object.mode_set(mode="OBJECT")


def evaluated(obj, mod_name):
    dg = bpy.context.evaluated_depsgraph_get()
    dg.update()
    oe = obj.evaluated_get(dg)
    return oe, oe.modifiers[mod_name], oe.particle_systems[0]


def read_hair(obj, mod_name):
    """Every hair's keys in world space and its root UV (glTF's V), from the evaluated
    particles."""
    oe, me, pe = evaluated(obj, mod_name)
    mw = oe.matrix_world
    pts = np.array([[tuple(mw @ k.co_object(oe, me, p)) for k in p.hair_keys]
                    for p in pe.particles])
    uv = np.array([tuple(pe.uv_on_emitter(me, particle=p, particle_no=i, uv_no=0))
                   for i, p in enumerate(pe.particles)])
    uv[:, 1] = 1.0 - uv[:, 1]
    return pts, uv


def comb(obj, mod_name, dirs_b, lengths):
    """Sets every hair's keys to a straight line from its root (world space, Blender axes)."""
    # Particle edit mode would push keys out of the mesh where a hair crosses it (a leg, the
    # tail) and keep lengths: the rule's hair is wanted as it is.
    pe_tool = bpy.context.scene.tool_settings.particle_edit
    pe_tool.use_emitter_deflect = False
    pe_tool.use_preserve_length = False
    pe_tool.use_preserve_root = False
    pe_tool.use_auto_velocity = False
    toggle_particle_edit(obj)  # makes the edit-mode hair that the next toggle writes back
    oe, me, pe = evaluated(obj, mod_name)
    inv = oe.matrix_world.inverted()
    for i, p in enumerate(pe.particles):
        keys = p.hair_keys
        root = oe.matrix_world @ keys[0].co_object(oe, me, p)
        d = Vector(dirs_b[i]) * float(lengths[i])
        for k, key in enumerate(keys):
            key.co_object_set(oe, me, p, inv @ (root + d * (k / (len(keys) - 1))))
    toggle_particle_edit(obj)


def render(path, obj, mod, hair_width, info):
    scene = bpy.context.scene
    scene.render.engine = "BLENDER_WORKBENCH"
    scene.render.resolution_x = scene.render.resolution_y = 256
    scene.render.resolution_percentage = 100
    scene.render.film_transparent = False
    scene.render.hair_type = "STRAND"  # a line per hair: guides are thinner than a pixel
    scene.render.hair_subdiv = 1
    scene.display.shading.light = "STUDIO"
    scene.display.shading.color_type = "MATERIAL"
    scene.display.render_aa = "8"
    world = bpy.data.worlds.new("pelage") if scene.world is None else scene.world
    scene.world = world
    world.color = (0.18, 0.2, 0.24)
    skin = bpy.data.materials.new("pelage skin")
    skin.diffuse_color = (0.55, 0.5, 0.47, 1.0)
    hair = bpy.data.materials.new("pelage hair")
    hair.diffuse_color = (0.85, 0.42, 0.12, 1.0) if info["kind"] == "fox" else (0.9, 0.75, 0.45, 1.0)
    obj.data.materials.clear()
    obj.data.materials.append(skin)
    obj.data.materials.append(hair)
    s = mod.particle_system.settings
    s.material = 2
    s.root_radius, s.tip_radius, s.radius_scale = 1.0, 0.25, hair_width * 0.5
    lo = np.array([min(v[k] for v in obj.bound_box) for k in range(3)])
    hi = np.array([max(v[k] for v in obj.bound_box) for k in range(3)])
    mw = np.array(obj.matrix_world)
    corners = np.array([[x, y, z] for x in (lo[0], hi[0]) for y in (lo[1], hi[1])
                        for z in (lo[2], hi[2])]) @ mw[:3, :3].T + mw[:3, 3]
    center = corners.mean(0)
    radius = np.linalg.norm(corners - center, axis=1).max()
    # 3/4 view: front right, from above (the Fox's head is toward Blender -Y).
    view = np.array([1.0, -1.1, 0.6])
    view /= np.linalg.norm(view)
    cam_data = bpy.data.cameras.new("pelage camera")
    cam_data.lens_unit = "FOV"
    cam_data.angle = math.radians(35)
    dist = 0.85 * radius / math.sin(cam_data.angle / 2)  # the bounding sphere is loose
    cam_data.clip_end = dist * 4
    cam_data.clip_start = dist * 1e-3
    cam = bpy.data.objects.new("pelage camera", cam_data)
    scene.collection.objects.link(cam)
    cam.location = Vector(center + view * dist)
    cam.rotation_euler = Vector(-view).to_track_quat("-Z", "Y").to_euler()
    scene.camera = cam
    scene.render.filepath = os.path.abspath(path)
    scene.render.image_settings.file_format = "PNG"
    bpy.ops.render.render(write_still=True)
    if not os.path.isfile(path):
        fail(f"{path}: the render wrote no picture")


def main():
    t0 = time.time()
    opts = parse_args()
    Gf, Sdf, Usd, UsdGeom, Vt = import_pxr()
    bpy.ops.wm.read_factory_settings(use_empty=True)
    if opts["model"] == "sphere":
        obj, info = make_sphere()
    else:
        obj, info = make_fox(opts["fox"])

    # The rest surface, in world space, as the particles are emitted from it.
    dg = bpy.context.evaluated_depsgraph_get()
    co_b, tris, tri_uv = mesh_arrays(obj.evaluated_get(dg))
    co_g = to_gltf(co_b)
    lo, hi = co_g.min(0), co_g.max(0)
    diag = float(np.linalg.norm(hi - lo))
    if opts["model"] == "sphere":
        base_length = 0.15
    else:
        base_length = 0.06 * diag
    mod = add_hair(obj, opts["hairs"], base_length)
    mod_name = mod.name

    # The roots Blender chose, and the rule's direction and length at each (glTF axes).
    roots_b, _ = read_hair(obj, mod_name)
    roots_b = roots_b[:, 0]
    if len(roots_b) != opts["hairs"]:
        fail(f"Blender made {len(roots_b)} hairs, not {opts['hairs']}")
    normals_b = root_normals(co_b, tris, welded_normals(co_b, tris), roots_b)
    roots_g, normals_g = to_gltf(roots_b), to_gltf(normals_b)
    if opts["model"] == "sphere":
        dirs_g = lay(normals_g, np.array([0.0, -1.0, 0.0]), 60.0, np.array([1.0, 0.0, 0.0]))
        lengths = 0.15 * (1.0 + 0.5 * roots_g[:, 1])
        groups = np.zeros(len(roots_g), dtype=np.int64)
        rule = {"along": [0, -1, 0], "angle_from_normal_deg": 60,
                "length": "0.15 * (1 + 0.5 * y_root)"}
    else:
        axis = fox_axis(info)
        info["head_to_tail_axis_gltf"] = list(axis)
        leg_height = lo[1] + 0.35 * (hi[1] - lo[1])
        # "In front of the tail": the tail hangs down to 13% of the height behind the hind
        # legs; along the axis, legs are within the first 72% from the head's end.
        along = roots_g @ axis
        a_lo, a_hi = (co_g @ axis).min(), (co_g @ axis).max()
        legs = (roots_g[:, 1] < leg_height) & (along < a_lo + 0.72 * (a_hi - a_lo))
        groups = legs.astype(np.int64)
        dirs_g = lay(normals_g, axis, 50.0, np.array([0.0, -1.0, 0.0]))
        lengths = base_length * np.where(legs, 0.5, 1.0)
        rule = {"along": list(axis), "angle_from_normal_deg": 50,
                "length": f"0.06 * diagonal ({diag:.4f}) = {base_length:.4f}; half on legs",
                "legs": f"y < {leg_height:.4f} and dot(root, along) < {a_lo + 0.72 * (a_hi - a_lo):.4f}"}

    comb(obj, mod_name, to_blender(dirs_g), lengths)

    # Read back what Blender holds now: these are the curves written.
    pts_b, uv = read_hair(obj, mod_name)
    pts_g = to_gltf(pts_b)
    got_dir = pts_g[:, -1] - pts_g[:, 0]
    got_len = np.linalg.norm(got_dir, axis=1)
    comb_err = float(np.max(np.linalg.norm(got_dir - dirs_g * lengths[:, None], axis=1)))
    root_shift = float(np.max(np.linalg.norm(pts_g[:, 0] - roots_g, axis=1)))
    if comb_err > 1e-3 * base_length:
        fail(f"the combed hair did not take: tip off the rule by {comb_err:g}")

    # Where the roots land, turned back to glTF space, on the source surface.
    if opts["model"] == "fox":
        ref_tris, ref_uv = read_glb_triangles(opts["fox"])
        surface = "the .glb's own triangles (POSITION, TEXCOORD_0)"
    else:
        ref_tris, ref_uv = co_g[tris], tri_uv
        surface = "Blender's sphere mesh"
    dist, uv_ref = nearest_on(ref_tris, pts_g[:, 0], ref_uv)
    uv_err = np.linalg.norm(uv - uv_ref, axis=1) if ref_uv is not None else np.zeros(1)

    # Widths: a guide's tuft, 2% of the base length at the root tapering to a quarter.
    w_root = 0.02 * base_length
    widths = np.tile(np.linspace(w_root, 0.25 * w_root, KEYS), len(pts_b))
    body_col = (0.85, 0.42, 0.12) if opts["model"] == "fox" else (0.9, 0.75, 0.45)
    colors = np.array([body_col, (0.3, 0.2, 0.14)])[groups]

    out = opts["out"]
    os.makedirs(os.path.dirname(os.path.abspath(out)), exist_ok=True)
    if os.path.exists(out):
        os.remove(out)
    stage = Usd.Stage.CreateNew(out)
    stage.GetRootLayer().documentation = (
        f"pelage test groom ({opts['model']}): {len(pts_b)} guide hairs made and combed in "
        "Blender (scripts/blender_groom_usd.py), read back from its evaluated hair particles. "
        "Blender's Z-up scene as Blender shows it: upAxis Z, metersPerUnit 1; turn to glTF's "
        "Y up with (x, y, z) -> (x, z, -y).")
    UsdGeom.SetStageUpAxis(stage, UsdGeom.Tokens.z)
    UsdGeom.SetStageMetersPerUnit(stage, 1.0)
    root = UsdGeom.Xform.Define(stage, "/Groom")
    stage.SetDefaultPrim(root.GetPrim())
    curves = UsdGeom.BasisCurves.Define(stage, "/Groom/Guides")
    curves.CreateTypeAttr(UsdGeom.Tokens.linear)
    curves.CreateWrapAttr(UsdGeom.Tokens.nonperiodic)
    curves.CreateCurveVertexCountsAttr(Vt.IntArray([KEYS] * len(pts_b)))
    points = Vt.Vec3fArray.FromNumpy(pts_b.reshape(-1, 3).astype(np.float32))
    curves.CreatePointsAttr(points)
    w = Vt.FloatArray.FromNumpy(widths.astype(np.float32))
    curves.CreateWidthsAttr(w)
    curves.SetWidthsInterpolation(UsdGeom.Tokens.vertex)
    curves.CreateExtentAttr(UsdGeom.Curves.ComputeExtent(points, w))
    pv = UsdGeom.PrimvarsAPI(curves.GetPrim())
    pv.CreatePrimvar("groom_root_uv", Sdf.ValueTypeNames.Float2Array, UsdGeom.Tokens.uniform).Set(
        Vt.Vec2fArray.FromNumpy(uv.astype(np.float32)))
    pv.CreatePrimvar("groom_group_id", Sdf.ValueTypeNames.IntArray, UsdGeom.Tokens.uniform).Set(
        Vt.IntArray.FromNumpy(groups.astype(np.int32)))
    pv.CreatePrimvar("groom_guide", Sdf.ValueTypeNames.IntArray, UsdGeom.Tokens.uniform).Set(
        Vt.IntArray([1] * len(pts_b)))
    curves.CreateDisplayColorPrimvar(UsdGeom.Tokens.uniform).Set(
        Vt.Vec3fArray.FromNumpy(colors.astype(np.float32)))
    stage.GetRootLayer().Save()

    if opts["truth"]:
        truth = {
            "model": opts["model"], "usd": os.path.abspath(out), "axes": "glTF, Y up",
            "usd_to_gltf": "(x, y, z) -> (x, z, -y)", "points_per_hair": KEYS,
            "normal": "welded area-weighted smooth normal at the root", "rule": rule,
            "model_info": info, "bounds_gltf": [list(lo), list(hi)], "diagonal": diag,
            "hairs": [{"root": [round(float(x), 6) for x in roots_g[i]],
                       "direction": [round(float(x), 6) for x in dirs_g[i]],
                       "length": round(float(lengths[i]), 6),
                       "normal": [round(float(x), 6) for x in normals_g[i]],
                       "root_uv": [round(float(x), 6) for x in uv[i]],
                       "group": int(groups[i])} for i in range(len(roots_g))]}
        with open(opts["truth"], "w") as f:
            json.dump(truth, f, indent=1)

    if opts["render"]:
        render(opts["render"], obj, mod, w_root, info)

    report = {
        "model": opts["model"], "usd": out, "hairs": len(pts_b), "points": int(pts_b.shape[0] * KEYS),
        "curve": "linear", "width_root": w_root, "base_length": base_length,
        "length_min": float(got_len.min()), "length_max": float(got_len.max()),
        "comb_max_error": comb_err, "root_shift_max": root_shift,
        "surface": surface, "root_to_surface_mean": float(dist.mean()),
        "root_to_surface_max": float(dist.max()),
        "root_uv_error_median": float(np.median(uv_err)), "root_uv_error_max": float(uv_err.max()),
        "groups": {str(g): int((groups == g).sum()) for g in np.unique(groups)},
        "bytes": os.path.getsize(out), "seconds": round(time.time() - t0, 2)}
    if opts["model"] == "fox":
        report["head_to_tail_axis_gltf"] = info["head_to_tail_axis_gltf"]
        report["head_to_tail_raw_gltf"] = [round(x, 3) for x in info.get("head_to_tail_raw_gltf", [])]
        report["fox_scale"] = [info["object_scale"], info.get("armature_scale")]
    if opts["model"] == "sphere":
        report["root_radius_error_max"] = float(np.abs(np.linalg.norm(pts_g[:, 0], axis=1) - 1).max())
    print("PELAGE_GROOM_USD " + json.dumps(report))


main()
