#!/usr/bin/env python3
"""The study behind kSmoothBnfGlobal (src/select_options.cpp; docs/methods/auto.md, "The smooth
regime at low noise"): bnf-global on a lambda x sigma-s grid against ASO preset smooth on six
organic shared clean meshes outside auto's held-out set, normal-direction noise 0.1 / 0.2 / 0.3,
seed 1. Writes OUT/grid.csv (MSAE in rad^2 per mesh, level, setting) and OUT/README.md (ratio to
ASO smooth: geometric mean over the meshes and the worst, per level).
Usage: OMP_NUM_THREADS=1 python3 scripts/smooth-regime-study.py [DATA] [OUT]
(DATA: ../shared/data; OUT: docs/results/auto/smooth-regime; needs the built module in
build/python or MESHDENOISE_BUILD_DIR)."""
import csv, itertools, math, os, sys

root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(os.environ.get("MESHDENOISE_BUILD_DIR", os.path.join(root, "build")), "python"))
import meshdenoise as md  # noqa: E402

data = sys.argv[1] if len(sys.argv) > 1 else os.path.join(root, "..", "shared", "data")
out = sys.argv[2] if len(sys.argv) > 2 else os.path.join(root, "docs", "results", "auto", "smooth-regime")
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from study_inputs import SMOOTH_REGIME_MESHES as MESHES, smooth_regime_inputs  # noqa: E402
LEVELS = [0.1, 0.2, 0.3]
LAMBDAS = [0.01, 0.02, 0.03, 0.05, 0.1]
SIGMAS = [0.5, 0.7, 1.0, 1.4, 2.0]
os.makedirs(out, exist_ok=True)
rows = []
for name, level, V0, F, N in smooth_regime_inputs(md, data, LEVELS):
    msae = lambda r: md.evaluate(r.V, F, V0, F)["msae"]  # noqa: E731
    rows.append([name, level, "aso-smooth", "", "", msae(md.denoise(N, F, method="aso", preset="smooth"))])
    for lam, sig in itertools.product(LAMBDAS, SIGMAS):
        r = md.denoise(N, F, method="bnf-global", preset=None, sigma_s=sig, **{"lambda": lam})
        rows.append([name, level, "bnf-global", lam, sig, msae(r)])
    print(name, level, flush=True)
with open(os.path.join(out, "grid.csv"), "w", newline="") as f:
    w = csv.writer(f)
    w.writerow(["mesh", "level", "method", "lambda", "sigma_s", "msae"])
    w.writerows(rows)
smooth = {(r[0], r[1]): r[5] for r in rows if r[2] == "aso-smooth"}
lines = ["# bnf-global against ASO smooth on organic meshes at low noise", "",
         "Made by `OMP_NUM_THREADS=1 python3 scripts/smooth-regime-study.py` (grid.csv: MSAE in rad^2). "
         "Meshes (../shared/data/clean, none in auto's held-out set): " + ", ".join(MESHES) +
         "; `md.add_noise(V, F, level, seed=1)` along the normals; bnf-global at lambda x sigma-s "
         "(its default vertex stage) against `md.denoise(..., method=\"aso\", preset=\"smooth\")`. "
         "Cells: MSAE ratio to ASO smooth, geometric mean over the six / the worst.", "",
         "| lambda, sigma-s | " + " | ".join(f"noise {l:g}" for l in LEVELS) + " |",
         "|---|" + "---|" * len(LEVELS)]
for lam, sig in itertools.product(LAMBDAS, SIGMAS):
    cells = []
    for level in LEVELS:
        q = [r[5] / smooth[(r[0], level)] for r in rows
             if r[2] == "bnf-global" and r[1] == level and r[3] == lam and r[4] == sig]
        cells.append(f"{math.exp(sum(map(math.log, q)) / len(q)):.3f} / {max(q):.2f}")
    lines.append(f"| {lam:g}, {sig:g} | " + " | ".join(cells) + " |")
open(os.path.join(out, "README.md"), "w").write("\n".join(lines) + "\n")
