"""Reads scripts/soak's logs (frame, resident KiB, live GPU objects), checks that memory and GPU
objects stay flat after the warm-up, and writes soak.json and soak-memory.png (stdlib only: the
PNG is written by hand with zlib, so the check runs wherever Python does).

Flat means: after the warm-up (the demo's first fifth of the samples; the viewer's script
warm-up, whose groom strokes fill the undo history to its bound), resident memory never rises
more than 5 % above its value at the end of the warm-up, and no kind of GPU object ever counts more than
at the end of the warm-up plus a little slack (a bake in flight holds its old textures for a
frame or two)."""
import json
import struct
import sys
import zlib

out, demo_s, viewer_s = sys.argv[1], int(sys.argv[2]), int(sys.argv[3])
# The viewer's warm-up ends when its script has done this many steps (scripts/soak).
warm_steps = int(sys.argv[4]) if len(sys.argv) > 4 else None
# How far resident memory may rise after the warm-up: 5 %, or 10 % for the short run, whose
# few hundred frames after the warm-up leave one re-bake's transient allocations a larger share
# (its sharper check is the GPU objects').
limit = float(sys.argv[5]) if len(sys.argv) > 5 else 0.05
KINDS = ["buffers", "textures", "texture_views", "bind_groups", "pipelines"]


def read(path):
    """The samples, and the frame at which each count of script steps was reached."""
    rows, steps = [], {}
    for line in open(path):
        if line.startswith("# steps "):
            f = line.split()
            steps.setdefault(int(f[2]), int(f[5]))
            continue
        if line.startswith("#") or not line.strip():
            continue
        f = line.split()
        rows.append([int(f[0]), int(f[1])] + [int(x) if x != "-" else -1 for x in f[2:7]])
    return rows, steps


def judge(name, rows, seconds, warm_frame=None):
    if len(rows) < 5:
        return {"name": name, "ok": False, "why": f"only {len(rows)} samples"}
    warm = max(2, len(rows) // 5)
    if warm_frame is not None:
        warm = max(2, next((i for i, r in enumerate(rows) if r[0] >= warm_frame), len(rows) - 3))
    if warm > len(rows) - 3:
        return {"name": name, "ok": False, "why": f"too few samples after the warm-up ({len(rows)} in all)"}
    base = rows[warm - 1]
    after = rows[warm:]
    rss_base, rss_max, rss_end = base[1], max(r[1] for r in after), rows[-1][1]
    growth = (rss_max - rss_base) / rss_base
    # Least-squares slope of resident memory after the warm-up, KiB per 1,000 frames.
    xs, ys = [r[0] for r in after], [r[1] for r in after]
    mx, my = sum(xs) / len(xs), sum(ys) / len(ys)
    var = sum((x - mx) ** 2 for x in xs) or 1
    slope = sum((x - mx) * (y - my) for x, y in zip(xs, ys)) / var * 1000
    gpu = {}
    ok = growth <= limit
    why = [] if ok else [f"resident memory rose {growth:.1%} after the warm-up"]
    for i, kind in enumerate(KINDS):
        b = base[2 + i]
        m = max(r[2 + i] for r in after)
        gpu[kind] = {"at_warm_up": b, "max_after": m, "end": rows[-1][2 + i]}
        slack = max(4, b // 20)
        if b >= 0 and m > b + slack:
            ok = False
            why.append(f"{kind} rose from {b} to {m}")
    return {
        "name": name,
        "frames": rows[-1][0],
        "seconds": seconds,
        "samples": len(rows),
        "warm_up_frames": rows[warm - 1][0],
        "rss_kib": {"start": rows[0][1], "at_warm_up": rss_base, "max_after": rss_max,
                    "end": rss_end, "growth_after_warm_up": round(growth, 4),
                    "slope_kib_per_1000_frames": round(slope, 1)},
        "gpu_objects": gpu,
        "ok": ok,
        "why": "; ".join(why),
    }


def plot(series, path, w=720, h=300):
    """Resident memory of each run against its frames, one panel a run."""
    img = bytearray(b"\xff" * (w * h * 3))

    def put(x, y, c):
        if 0 <= x < w and 0 <= y < h:
            i = (y * w + x) * 3
            img[i:i + 3] = bytes(c)

    colours = [(200, 60, 40), (40, 90, 200)]
    panel = w // len(series)
    for k, (name, rows) in enumerate(series):
        x0, x1, y0, y1 = k * panel + 30, (k + 1) * panel - 10, 20, h - 30
        for x in range(x0, x1):
            put(x, y1, (0, 0, 0))
        for y in range(y0, y1):
            put(x0, y, (0, 0, 0))
        if not rows:
            continue
        top = max(r[1] for r in rows) * 1.1
        fmax = max(r[0] for r in rows) or 1
        # Gridlines every 100 MiB.
        step = 100 * 1024
        v = step
        while v < top:
            y = y1 - int((y1 - y0) * v / top)
            for x in range(x0, x1, 3):
                put(x, y, (190, 190, 190))
            v += step
        prev = None
        for r in rows:
            p = (x0 + int((x1 - x0) * r[0] / fmax), y1 - int((y1 - y0) * r[1] / top))
            if prev:
                n = max(abs(p[0] - prev[0]), abs(p[1] - prev[1]), 1)
                for t in range(n + 1):
                    for d in (0, 1):
                        put(prev[0] + (p[0] - prev[0]) * t // n, prev[1] + (p[1] - prev[1]) * t // n + d, colours[k % 2])
            prev = p
    raw = b"".join(b"\x00" + bytes(img[y * w * 3:(y + 1) * w * 3]) for y in range(h))

    def chunk(kind, data):
        c = struct.pack(">I", len(data)) + kind + data
        return c + struct.pack(">I", zlib.crc32(kind + data) & 0xFFFFFFFF)

    png = b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, 8, 2, 0, 0, 0))
    png += chunk(b"IDAT", zlib.compress(raw, 9)) + chunk(b"IEND", b"")
    open(path, "wb").write(png)


demo, _ = read(f"{out}/demo.log")
viewer, steps = read(f"{out}/viewer.log")
warm_frame = None
if warm_steps is not None:
    reached = [f for n, f in steps.items() if n >= warm_steps]
    warm_frame = min(reached) if reached else None
report = [judge("demo", demo, demo_s), judge("viewer", viewer, viewer_s, warm_frame)]
json.dump(report, open(f"{out}/soak.json", "w"), indent=2)
plot([("demo", demo), ("viewer", viewer)], f"{out}/soak-memory.png")
for r in report:
    if "rss_kib" in r:
        m = r["rss_kib"]
        print(f"{r['name']}: {r['frames']} frames in {r['seconds']} s; resident {m['start'] // 1024} MiB at "
              f"the start, {m['at_warm_up'] // 1024} after the warm-up, {m['max_after'] // 1024} at most, "
              f"{m['end'] // 1024} at the end ({m['growth_after_warm_up']:+.1%}, "
              f"{m['slope_kib_per_1000_frames']:+.0f} KiB per 1,000 frames); GPU buffers "
              f"{r['gpu_objects']['buffers']['at_warm_up']} -> {r['gpu_objects']['buffers']['max_after']} at most: "
              f"{'flat' if r['ok'] else 'GROWS: ' + r['why']}")
    else:
        print(f"{r['name']}: {r['why']}")
print(f"wrote {out}/soak.json and {out}/soak-memory.png")
sys.exit(0 if all(r["ok"] for r in report) else 1)
