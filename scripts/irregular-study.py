#!/usr/bin/env python3
"""Auto on irregularly sampled meshes: shared clean meshes decimated by Open3D's quadric
decimation (simplify_quadric_decimation to 30 % and 50 % of the faces: coarse triangles on flat
and gently curved parts, small and sliver ones near features), then `md.add_noise` along the
normals at 0.2 and 0.4 (in mean edge lengths of the decimated mesh, seed 1). Per input: the
edge-length coefficient of variation (std / mean), the input's MSAE, auto (no options), ASO's
presets cad and smooth, RHM and bnf-global at their auto values; MSAE x 1e-3 rad^2 / flipped faces
against the decimated clean mesh. Writes OUT/irregular.csv and OUT/README.md.
Usage: OMP_NUM_THREADS=1 python3 scripts/irregular-study.py [DATA] [OUT]
(about 5 minutes; needs python3-open3d and the built module in build/python or
MESHDENOISE_BUILD_DIR)."""
import csv, os, sys

root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(os.environ.get("MESHDENOISE_BUILD_DIR", os.path.join(root, "build")), "python"))
import numpy as np  # noqa: E402
import open3d as o3d  # noqa: E402
import meshdenoise as md  # noqa: E402

data = sys.argv[1] if len(sys.argv) > 1 else os.path.join(root, "..", "shared", "data")
out = sys.argv[2] if len(sys.argv) > 2 else os.path.join(root, "docs", "results", "auto", "irregular")
MESHES = ["fandisk.obj", "block.obj", "part.obj", "bunny.obj", "bear.off", "nicolo.obj"]
RATIOS = [0.3, 0.5]
LEVELS = [0.2, 0.4]
RUNS = [("auto", {}), ("auto-off", dict(unfold="off")), ("cad", dict(method="aso", preset="cad")), ("smooth", dict(method="aso", preset="smooth")),
        ("rhm", dict(method="rhm")), ("bnf-global", dict(method="bnf-global"))]


def decimate(V, F, ratio):
    m = md.to_open3d(V, F).simplify_quadric_decimation(int(len(F) * ratio))
    m.remove_unreferenced_vertices()
    return np.asarray(m.vertices, float), np.asarray(m.triangles, np.int32)


os.makedirs(out, exist_ok=True)
rows = []
for name in MESHES:
    m = md.read(os.path.join(data, "clean", name))
    for ratio in RATIOS:
        V0, F = decimate(m.V, m.F, ratio)
        E = np.concatenate([F[:, [0, 1]], F[:, [1, 2]], F[:, [2, 0]]])
        L = np.linalg.norm(V0[E[:, 0]] - V0[E[:, 1]], axis=1)
        folded = md.unfold(V0, F).folded_faces  # the decimation's own fold-overs, as info counts them
        for level in LEVELS:
            N = md.add_noise(V0, F, level=level, seed=1)
            e_in = md.evaluate(N, F, V0, F)
            row = [name, ratio, len(F), L.std() / L.mean(), folded, level, e_in["msae"], e_in["flipped"]]
            for label, kw in RUNS:
                r = md.denoise(N, F, **kw)
                e = md.evaluate(r.V, F, V0, F)
                row += [e["msae"], e["flipped"]] + ([r.method] if label == "auto" else [])
            rows.append(row)
            print(name, ratio, level, flush=True)
header = ["mesh", "ratio", "faces", "edge_cv", "clean_folded", "level", "input", "input_flipped"]
for label, _ in RUNS:
    header += [label, label + "_flipped"] + (["auto_method"] if label == "auto" else [])
with open(os.path.join(out, "irregular.csv"), "w", newline="") as f:
    w = csv.writer(f)
    w.writerow(header)
    w.writerows(rows)
d = [dict(zip(header, r)) for r in rows]
lines = ["# Auto on irregularly sampled meshes", "",
         "Made by `OMP_NUM_THREADS=1 python3 scripts/irregular-study.py` (irregular.csv). Shared clean meshes "
         "decimated by Open3D's `simplify_quadric_decimation` to 30 % / 50 % of their faces (the clean "
         "reference is the decimated mesh), `md.add_noise(V, F, level, seed=1)` along the normals in mean "
         "edge lengths of the decimated mesh. 'edge cv': std / mean of the edge lengths (the shared clean "
         "meshes: 0.09-0.9); 'ref. folded': faces of the decimated clean mesh that the fold test of "
         "docs/methods/unfold.md flags (the decimation's own fold-overs). Cells: MSAE x 1e-3 rad^2 / flipped "
         "faces against the decimated clean mesh; auto has no options, 'auto, unfold off' is "
         "`md.denoise(V, F, unfold=\"off\")` (the same choice without the fold repair), rhm and bnf-global "
         "run at their auto values.", "",
         "| mesh | kept | faces | edge cv | ref. folded | level | input | auto (method) | auto, unfold off "
         "| cad | smooth | rhm | bnf-global |",
         "|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
cell = lambda r, k: f"{1e3 * r[k]:.1f} / {r[k + '_flipped']}"  # noqa: E731
for r in d:
    lines.append(f"| {r['mesh']} | {r['ratio']:g} | {r['faces']} | {r['edge_cv']:.2f} | {r['clean_folded']} | "
                 f"{r['level']:g} | {cell(r, 'input')} | {cell(r, 'auto')} ({r['auto_method']}) | "
                 f"{cell(r, 'auto-off')} | {cell(r, 'cad')} | {cell(r, 'smooth')} | {cell(r, 'rhm')} | "
                 f"{cell(r, 'bnf-global')} |")
gm = lambda xs: float(np.exp(np.mean(np.log(xs))))  # noqa: E731


def summary(key, rs):
    presets = [r[key] / min(r["cad"], r["smooth"]) for r in rs]
    best = [r[key] / min(r["cad"], r["smooth"], r["rhm"], r["bnf-global"]) for r in rs]
    return (f"<= 1.05 x the better of cad and smooth on {sum(x <= 1.05 for x in presets)} of {len(rs)} "
            f"inputs (geometric mean of it / min(cad, smooth) {gm(presets):.3f}, worst {max(presets):.2f}); "
            f"it / the best of the four other columns: geometric mean {gm(best):.3f}, worst {max(best):.2f}")


unfolded = [r for r in d if r["clean_folded"] == 0]
lines += ["", f"auto {summary('auto', d)}.", "",
          f"auto with unfold off {summary('auto-off', d)}.", "",
          f"On the {len(unfolded)} inputs whose reference has no folded face: auto {summary('auto', unfolded)}."]
with open(os.path.join(out, "README.md"), "w") as f:
    f.write("\n".join(lines) + "\n")
