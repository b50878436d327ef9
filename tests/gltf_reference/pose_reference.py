#!/usr/bin/env python3
"""Independent reference for `pelage pose`: glTF 2.0 animation sampling and skinning.

Written from the glTF 2.0 specification only (sections 3.5 nodes, 3.6 accessors, 3.7.3 skins,
3.11 animations and Appendix C interpolation), using the Python standard library and double
precision, so that it shares no code and no float32 rounding with pelage. It parses .gltf
(external or data-URI buffers) and .glb itself (json + struct + base64).

usage: pose_reference.py ASSET [--clip NAME|INDEX] [--time SECONDS]

Prints {"model", "clip", "clip_name", "time", "nodes": [{"node", "mesh", "skin",
"primitives": [{"primitive", "positions": [x0, y0, z0, ...]}]}]}: one entry per node of the
default scene (else scene 0) that has a mesh, in depth-first order (children in listed order).
"""

import base64
import json
import math
import os
import struct
import sys
import urllib.parse

COMPONENT = {5120: ("b", 1), 5121: ("B", 1), 5122: ("h", 2), 5123: ("H", 2), 5125: ("I", 4), 5126: ("f", 4)}
SHAPE = {"SCALAR": (1, 1), "VEC2": (2, 1), "VEC3": (3, 1), "VEC4": (4, 1), "MAT2": (2, 2), "MAT3": (3, 3), "MAT4": (4, 4)}


def fail(msg):
    sys.stderr.write("pose_reference: %s\n" % msg)
    sys.exit(1)


def load(path):
    with open(path, "rb") as f:
        data = f.read()
    bin_chunk = None
    if data[:4] == b"glTF":
        _, _, length = struct.unpack_from("<III", data, 0)
        off = 12
        doc = None
        while off + 8 <= min(length, len(data)):
            clen, ctype = struct.unpack_from("<II", data, off)
            chunk = data[off + 8: off + 8 + clen]
            if ctype == 0x4E4F534A:
                doc = json.loads(chunk.decode("utf-8"))
            elif ctype == 0x004E4942 and bin_chunk is None:
                bin_chunk = chunk
            off += 8 + clen
    else:
        doc = json.loads(data.decode("utf-8"))
    base = os.path.dirname(os.path.abspath(path))
    buffers = []
    for b in doc.get("buffers", []):
        uri = b.get("uri")
        if uri is None:
            buffers.append(bin_chunk)
        elif uri.startswith("data:"):
            buffers.append(base64.b64decode(uri.split(",", 1)[1]))
        else:
            with open(os.path.join(base, urllib.parse.unquote(uri)), "rb") as f:
                buffers.append(f.read())
    return doc, buffers


def read_accessor(doc, buffers, index):
    """List of elements, each a list of floats (matrices column-major)."""
    acc = doc["accessors"][index]
    fmt, size = COMPONENT[acc["componentType"]]
    rows, cols = SHAPE[acc["type"]]
    col_bytes = size * rows
    if cols > 1 and col_bytes % 4:
        col_bytes += 4 - col_bytes % 4  # matrix columns are 4-byte aligned
    elem = col_bytes * cols
    count = acc["count"]
    norm = acc.get("normalized", False)

    def decode(raw, off):
        out = []
        for c in range(cols):
            for r in range(rows):
                v = struct.unpack_from("<" + fmt, raw, off + c * col_bytes + r * size)[0]
                if norm:
                    v = {"b": lambda x: max(x / 127.0, -1.0), "B": lambda x: x / 255.0,
                         "h": lambda x: max(x / 32767.0, -1.0), "H": lambda x: x / 65535.0}[fmt](v)
                out.append(float(v))
        return out

    if "bufferView" in acc:
        view = doc["bufferViews"][acc["bufferView"]]
        raw = buffers[view["buffer"]]
        start = view.get("byteOffset", 0) + acc.get("byteOffset", 0)
        stride = view.get("byteStride", elem)
        values = [decode(raw, start + i * stride) for i in range(count)]
    else:
        values = [[0.0] * (rows * cols) for _ in range(count)]
    sparse = acc.get("sparse")
    if sparse:
        iv = doc["bufferViews"][sparse["indices"]["bufferView"]]
        ifmt, isize = COMPONENT[sparse["indices"]["componentType"]]
        ioff = iv.get("byteOffset", 0) + sparse["indices"].get("byteOffset", 0)
        vv = doc["bufferViews"][sparse["values"]["bufferView"]]
        voff = vv.get("byteOffset", 0) + sparse["values"].get("byteOffset", 0)
        for k in range(sparse["count"]):
            i = struct.unpack_from("<" + ifmt, buffers[iv["buffer"]], ioff + k * isize)[0]
            values[i] = decode(buffers[vv["buffer"]], voff + k * elem)
    return values


# --- 4x4 matrices as row-major lists of 4 rows -------------------------------------------

def mat_from_columns(m16):
    return [[m16[c * 4 + r] for c in range(4)] for r in range(4)]


def mat_mul(a, b):
    return [[sum(a[r][k] * b[k][c] for k in range(4)) for c in range(4)] for r in range(4)]


def identity():
    return [[1.0 if r == c else 0.0 for c in range(4)] for r in range(4)]


def quat_normalize(q):
    n = math.sqrt(sum(x * x for x in q))
    return [x / n for x in q] if n > 0 else [0.0, 0.0, 0.0, 1.0]


def trs_matrix(t, q, s):
    x, y, z, w = quat_normalize(q)
    r = [[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
         [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
         [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]]
    return [[r[i][0] * s[0], r[i][1] * s[1], r[i][2] * s[2], t[i]] for i in range(3)] + [[0.0, 0.0, 0.0, 1.0]]


def transform_point(m, p):
    return [m[r][0] * p[0] + m[r][1] * p[1] + m[r][2] * p[2] + m[r][3] for r in range(3)]


# --- animation (glTF 2.0 section 3.11, Appendix C) ---------------------------------------

def slerp(a, b, s):
    a, b = quat_normalize(a), quat_normalize(b)
    d = sum(x * y for x, y in zip(a, b))
    if d < 0:
        b, d = [-x for x in b], -d
    if d > 0.9995:
        return quat_normalize([x + s * (y - x) for x, y in zip(a, b)])
    theta = math.acos(min(d, 1.0))
    wa = math.sin((1 - s) * theta) / math.sin(theta)
    wb = math.sin(s * theta) / math.sin(theta)
    return quat_normalize([wa * x + wb * y for x, y in zip(a, b)])


def sample(times, values, interp, t, is_rot):
    n = len(times)
    cubic = interp == "CUBICSPLINE"

    def val(k):
        return values[3 * k + 1] if cubic else values[k]

    if t <= times[0]:
        out = val(0)
    elif t >= times[-1]:
        out = val(n - 1)
    else:
        k = 0
        while not (times[k] <= t < times[k + 1]):
            k += 1
        td = times[k + 1] - times[k]
        s = (t - times[k]) / td
        if interp == "STEP":
            out = values[k]
        elif interp == "LINEAR":
            if is_rot:
                return slerp(values[k], values[k + 1], s)
            out = [x + s * (y - x) for x, y in zip(values[k], values[k + 1])]
        else:
            p0, m0 = values[3 * k + 1], [td * x for x in values[3 * k + 2]]
            p1, m1 = values[3 * (k + 1) + 1], [td * x for x in values[3 * (k + 1)]]
            s2, s3 = s * s, s * s * s
            out = [(2 * s3 - 3 * s2 + 1) * a + (s3 - 2 * s2 + s) * b + (-2 * s3 + 3 * s2) * c + (s3 - s2) * d
                   for a, b, c, d in zip(p0, m0, p1, m1)]
    return quat_normalize(out) if is_rot else list(out)


def main(argv):
    args = {"clip": None, "time": None}
    path = None
    i = 0
    while i < len(argv):
        if argv[i] in ("--clip", "--time"):
            args[argv[i][2:]] = argv[i + 1]
            i += 2
        else:
            path = argv[i]
            i += 1
    if path is None:
        fail(__doc__)
    doc, buffers = load(path)
    nodes = doc.get("nodes", [])
    anims = doc.get("animations", [])

    clip = None
    if args["clip"] is not None:
        names = [a.get("name") for a in anims]
        if args["clip"] in names:
            clip = names.index(args["clip"])
        elif args["clip"].isdigit() and int(args["clip"]) < len(anims):
            clip = int(args["clip"])
        else:
            fail("no clip %r" % args["clip"])
    time = float(args["time"]) if (clip is not None and args["time"] is not None) else (0.0 if clip is not None else None)

    # Local TRS (or matrix) per node; animation overrides TRS components.
    local = []
    for n in nodes:
        if "matrix" in n:
            local.append({"matrix": mat_from_columns(n["matrix"])})
        else:
            local.append({"t": n.get("translation", [0, 0, 0]), "r": n.get("rotation", [0, 0, 0, 1]),
                          "s": n.get("scale", [1, 1, 1])})
    if clip is not None:
        a = anims[clip]
        for ch in a["channels"]:
            path_ = ch["target"]["path"]
            if path_ not in ("translation", "rotation", "scale") or "node" not in ch["target"]:
                continue
            smp = a["samplers"][ch["sampler"]]
            times = [v[0] for v in read_accessor(doc, buffers, smp["input"])]
            values = read_accessor(doc, buffers, smp["output"])
            v = sample(times, values, smp.get("interpolation", "LINEAR"), time, path_ == "rotation")
            loc = local[ch["target"]["node"]]
            loc.pop("matrix", None)  # animated nodes use TRS (section 3.5.3)
            loc.setdefault("t", [0, 0, 0]); loc.setdefault("r", [0, 0, 0, 1]); loc.setdefault("s", [1, 1, 1])
            loc[{"translation": "t", "rotation": "r", "scale": "s"}[path_]] = v

    parent = {}
    for i_, n in enumerate(nodes):
        for c in n.get("children", []):
            parent[c] = i_
    world = {}

    def world_of(i_):
        if i_ not in world:
            loc = local[i_]
            m = loc["matrix"] if "matrix" in loc else trs_matrix(loc["t"], loc["r"], loc["s"])
            world[i_] = mat_mul(world_of(parent[i_]), m) if i_ in parent else m
        return world[i_]

    scenes = doc.get("scenes", [])
    scene = scenes[doc.get("scene", 0)] if scenes else {"nodes": []}
    order = []
    stack = list(reversed(scene.get("nodes", [])))
    while stack:
        n = stack.pop()
        order.append(n)
        stack.extend(reversed(nodes[n].get("children", [])))

    out_nodes = []
    for n in order:
        node = nodes[n]
        if "mesh" not in node:
            continue
        skin = node.get("skin")
        joint_mats = None
        if skin is not None:
            sk = doc["skins"][skin]
            ibms = read_accessor(doc, buffers, sk["inverseBindMatrices"]) if "inverseBindMatrices" in sk else None
            joint_mats = [mat_mul(world_of(j), mat_from_columns(ibms[k]) if ibms else identity())
                          for k, j in enumerate(sk["joints"])]
        prims = []
        for pi, prim in enumerate(doc["meshes"][node["mesh"]]["primitives"]):
            attrs = prim["attributes"]
            pos = read_accessor(doc, buffers, attrs["POSITION"]) if "POSITION" in attrs else []
            sets = sorted(int(k.split("_")[1]) for k in attrs if k.startswith("JOINTS_"))
            flat = []
            if joint_mats is not None and sets and all("WEIGHTS_%d" % s in attrs for s in sets):
                js = [read_accessor(doc, buffers, attrs["JOINTS_%d" % s]) for s in sets]
                ws = [read_accessor(doc, buffers, attrs["WEIGHTS_%d" % s]) for s in sets]
                for v, p in enumerate(pos):
                    infl = [(int(j[v][c]), w[v][c]) for j, w in zip(js, ws) for c in range(4)]
                    if len(infl) > 4:
                        infl = sorted(infl, key=lambda x: -x[1])[:4]
                    total = sum(w for _, w in infl if w != 0.0)
                    if not total > 0:
                        flat.extend(p)
                        continue
                    acc = [0.0, 0.0, 0.0]
                    for j, w in infl:
                        if w == 0.0:
                            continue
                        q = transform_point(joint_mats[j], p)
                        acc = [a_ + (w / total) * b_ for a_, b_ in zip(acc, q)]
                    flat.extend(acc)
            else:
                m = world_of(n)
                for p in pos:
                    flat.extend(transform_point(m, p))
            prims.append({"primitive": pi, "positions": flat})
        out_nodes.append({"node": n, "mesh": node["mesh"], "skin": skin, "primitives": prims})

    result = {"model": os.path.splitext(os.path.basename(path))[0], "clip": clip,
              "clip_name": anims[clip].get("name") if clip is not None else None, "time": time, "nodes": out_nodes}
    json.dump(result, sys.stdout)
    sys.stdout.write("\n")


if __name__ == "__main__":
    main(sys.argv[1:])
