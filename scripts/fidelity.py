"""scripts/fidelity's work: pelage's fur against Blender Cycles on the same scene.

For each coat (the built-in wolf, dark; the same wolf in the `cream` preset, pale) and each
angle between the view and the light (0, 45, 90, 180 degrees: the light turned about the
vertical from the camera's direction), it renders pelage's shells, hybrid (shells, fins and
strands: the default) and ray march, exports the reference scene
(`pelage render --export-reference`) and renders it with Cycles (scripts/cycles-reference), then
scores each of pelage's pictures against Cycles' with `pelage compare` (FLIP over the frame and
over the subject's footprint, and the footprint's luminance ratio). Writes OUT/fidelity.json and
OUT/contact-sheet.png (a row per coat and angle; columns: Cycles, shells, hybrid, ray march).

    python3 scripts/fidelity.py PELAGE OUT [--tiny] [--samples N] [--size N]

--reuse-cycles: keep the Cycles pictures (and their reference scenes) already in OUT and draw
only pelage's again: for trying a change to pelage's lighting against the same references.

--presets DIR: the coats' fur from DIR/wolf.toml and DIR/cream.toml instead of the built-in
presets (for trying a look against the same references).

--tiny: the CI case: the built-in sphere with its cream fur, 64x64, one angle (45), a few
thousand hairs, 8 samples, shells and hybrid only: it checks that the pipeline works, not the
figures.
"""
import json
import math
import os
import subprocess
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from pngio import read_png, write_png  # noqa: E402

here = os.path.dirname(os.path.abspath(__file__))
args = sys.argv[1:]
if len(args) < 2:
    print(__doc__, file=sys.stderr)
    sys.exit(2)
pelage, out = os.path.abspath(args[0]), os.path.abspath(args[1])
tiny = "--tiny" in args
reuse = "--reuse-cycles" in args


def option(name, default):
    if name in args:
        i = args.index(name)
        if i + 1 >= len(args):
            sys.exit(f"fidelity: {name} needs a value")
        return args[i + 1]
    return default


samples = int(option("--samples", "8" if tiny else "128"))
size = int(option("--size", "64" if tiny else "256"))
os.makedirs(out, exist_ok=True)


def run(cmd, **kw):
    start = time.time()
    p = subprocess.run(cmd, capture_output=True, text=True, **kw)
    if p.returncode != 0:
        sys.stderr.write(p.stdout[-2000:] + p.stderr[-4000:])
        sys.exit(f"fidelity: {' '.join(cmd)} failed ({p.returncode})")
    return p.stdout, time.time() - start


if tiny:
    coats = [("cream sphere", ["--mesh", "sphere", "--fur", "sphere"], [])]
    angles = [45]
    modes = {"shells": ["--fur-mode", "shells"], "hybrid": []}
    hairs = ["--reference-hairs", "3000"]
else:
    wolf = os.path.join(out, "wolf.glb")
    run([pelage, "export-creature", wolf])
    presets = option("--presets", None)
    fur = (lambda name: os.path.join(os.path.abspath(presets), f"{name}.toml")) if presets else (lambda name: name)
    coats = [
        ("wolf", [wolf, "--fur", fur("wolf")], ["--zoom", "1.6"]),
        ("cream wolf", [wolf, "--fur", fur("cream")], ["--zoom", "1.6"]),
    ]
    angles = [0, 45, 90, 180]
    modes = {"shells": ["--fur-mode", "shells"], "hybrid": [], "raymarch": ["--fur-mode", "raymarch"]}
    hairs = []

common = ["--size", f"{size}x{size}", "--no-ground", "--time", "0.4"]
# The Cycles figures of an earlier run, for --reuse-cycles.
before = {}
if reuse and os.path.exists(os.path.join(out, "fidelity.json")):
    for c in json.load(open(os.path.join(out, "fidelity.json")))["cases"]:
        before[(c["coat"], c["angle"])] = {
            "render_seconds": c["cycles"]["render_seconds"],
            "curves": c["cycles"]["curves"],
            "wall_seconds": c["cycles"]["seconds"],
        }
cases = []
for coat, subject, framing in coats:
    slug = coat.replace(" ", "-")
    # The camera pelage frames the subject with (read from a reference of one hair).
    probe = os.path.join(out, f"{slug}-probe")
    run([pelage, "render", *subject, *common, *framing, "--out", probe + ".png",
         "--export-reference", probe, "--reference-hairs", "1"])
    cam = json.load(open(os.path.join(probe, "reference.json")))["camera"]
    view = [e - t for e, t in zip(cam["eye"], cam["target"])]
    n = math.sqrt(sum(v * v for v in view))
    view = [v / n for v in view]
    for angle in angles:
        a = math.radians(angle)
        # The light turned about +Y from the direction toward the camera.
        light = [view[0] * math.cos(a) + view[2] * math.sin(a), view[1],
                 -view[0] * math.sin(a) + view[2] * math.cos(a)]
        light_arg = ",".join(f"{c:.5f}" for c in light)
        case = {"coat": coat, "angle": angle, "light": light, "modes": {}}
        stem = os.path.join(out, f"{slug}-{angle}")
        ref_dir = stem + "-reference"
        pictures = {}
        for mode, extra in modes.items():
            png = f"{stem}-{mode}.png"
            _, seconds = run([pelage, "render", *subject, *common, *framing, *extra,
                              "--light", light_arg, "--out", png])
            pictures[mode] = png
            case["modes"][mode] = {"seconds": round(seconds, 2)}
        cycles_png = stem + "-cycles.png"
        kept = os.path.join(ref_dir, "cycles.json")
        if reuse and os.path.exists(cycles_png) and (os.path.exists(kept) or (coat, angle) in before):
            report = json.load(open(kept)) if os.path.exists(kept) else before[(coat, angle)]
            seconds = report.get("wall_seconds", 0.0)
        else:
            run([pelage, "render", *subject, *common, *framing, "--light", light_arg,
                 "--out", stem + "-exported.png", "--export-reference", ref_dir, *hairs])
            report, seconds = run(["bash", os.path.join(here, "cycles-reference"), ref_dir,
                                   cycles_png, "--samples", str(samples)])
            report = json.loads(report.strip().splitlines()[-1])
            report["wall_seconds"] = round(seconds, 2)
            json.dump(report, open(kept, "w"))
        case["cycles"] = {"seconds": round(seconds, 2), "render_seconds": report["render_seconds"],
                          "curves": report["curves"], "samples": samples}
        for mode, png in pictures.items():
            score, _ = run([pelage, "compare", cycles_png, png, "--json"])
            s = json.loads(score)
            case["modes"][mode].update({
                "flip": round(s["flip"], 4),
                "flip_footprint": round(s["flip_footprint"], 4),
                "luminance_ratio": round(s["luminance_ratio"], 3),
                "mean": [round(c, 4) for c in s["test_mean"]],
            })
            case["cycles"]["mean"] = [round(c, 4) for c in s["reference_mean"]]
        cases.append(case)
        print(f"{coat} {angle}: Cycles {case['cycles']['render_seconds']} s; " + ", ".join(
            f"{m} FLIP {r['flip']} (footprint {r['flip_footprint']}, luminance x{r['luminance_ratio']}, {r['seconds']} s)"
            for m, r in case["modes"].items()), flush=True)
        case["pictures"] = {"cycles": os.path.basename(cycles_png),
                            **{m: os.path.basename(p) for m, p in pictures.items()}}

means = {m: round(sum(c["modes"][m]["flip"] for c in cases) / len(cases), 4) for m in modes}
means_fp = {m: round(sum(c["modes"][m]["flip_footprint"] for c in cases) / len(cases), 4) for m in modes}
summary = {
    "size": size,
    "samples": samples,
    "tiny": tiny,
    "cases": cases,
    "mean_flip": means,
    "mean_flip_footprint": means_fp,
}
tmp = os.path.join(out, "fidelity.json.tmp")
json.dump(summary, open(tmp, "w"), indent=2)
os.replace(tmp, os.path.join(out, "fidelity.json"))

# The contact sheet: a row per case, Cycles first, then each of pelage's modes.
gap = 4
cols = ["cycles", *modes]
rows_px = []
for c in cases:
    cells = [read_png(os.path.join(out, c["pictures"][k]))[2] for k in cols]
    h = len(cells[0])
    for y in range(h):
        row = []
        for i, cell in enumerate(cells):
            if i:
                row += [(255, 255, 255)] * gap
            row += cell[y]
        rows_px.append(row)
    rows_px += [[(255, 255, 255)] * len(rows_px[-1]) for _ in range(gap)]
write_png(os.path.join(out, "contact-sheet.png"), rows_px[:-gap])
print(json.dumps({"mean_flip": means, "mean_flip_footprint": means_fp}))
print(f"wrote {out}/fidelity.json and {out}/contact-sheet.png ({len(cases)} rows: {', '.join(cols)})")
