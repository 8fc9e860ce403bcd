#!/usr/bin/env python3
"""The study behind kSmoothBnfGlobal's lambda below noise 0.12 (src/select_options.cpp;
docs/methods/auto.md, "The smooth regime at low noise"): bnf-global at sigma-s 1 (ASO's vertex
stage, as auto runs it) on a lambda grid, at the old fixed lambda 0.05 and at the rule
lambda = 0.006 / level (within [0.05, 0.7]), on the six organic shared clean meshes of
smooth-regime-study.py at normal-direction noise 0 / 0.03 / 0.05 / 0.1 / 0.2, seed 1. The level
is the one auto uses (its reason line: the RMS level for inputs read as impulsive, printed to 3
digits, so the rule's lambda here can differ from auto's in the 4th: camel clean 8.19e-3 here
against auto's 8.20e-3). Writes
OUT/lambda.csv (MSAE in rad^2) and OUT/lambda.md.
Usage: OMP_NUM_THREADS=1 python3 scripts/smooth-regime-lambda-study.py [DATA] [OUT]
(about 4 minutes; needs the built module in build/python or MESHDENOISE_BUILD_DIR)."""
import csv, math, os, re, sys

root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(os.environ.get("MESHDENOISE_BUILD_DIR", os.path.join(root, "build")), "python"))
import meshdenoise as md  # noqa: E402

data = sys.argv[1] if len(sys.argv) > 1 else os.path.join(root, "..", "shared", "data")
out = sys.argv[2] if len(sys.argv) > 2 else os.path.join(root, "docs", "results", "auto", "smooth-regime")
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from study_inputs import SMOOTH_REGIME_MESHES as MESHES, smooth_regime_inputs  # noqa: E402
LEVELS = [0, 0.03, 0.05, 0.1, 0.2]
GRID = [0.05, 0.1, 0.2, 0.35, 0.5, 0.7]
C, LO, HI = 0.006, 0.05, 0.7  # the rule under study (as in src/select_options.cpp at the time)


def used_level(auto):
    """The noise level auto worked with: the RMS level when its reason says impulsive."""
    m = re.search(r"the RMS level ([0-9.e+-]+) used as the noise level", auto["reason"])
    return float(m.group(1)) if m else auto["noise_level"]


os.makedirs(out, exist_ok=True)
rows = []
for name, level, V0, F, N in smooth_regime_inputs(md, data, LEVELS):
    msae = lambda V: md.evaluate(V, F, V0, F)["msae"]  # noqa: E731
    a = md.denoise(N, F)
    lv = used_level(a.auto)
    rule = min(HI, max(LO, C / max(lv, 1e-12)))
    gbf = lambda lam: msae(md.denoise(N, F, method="bnf-global", preset=None, sigma_s=1.0, vertex_update="zhang",  # noqa: E731
                                      vertex_iterations=30, **{"lambda": lam}).V)
    grid = {lam: gbf(lam) for lam in GRID}
    rows.append([name, level, lv, msae(N), a.method, msae(a.V), rule, gbf(rule)] + [grid[g] for g in GRID])
    print(name, level, flush=True)
with open(os.path.join(out, "lambda.csv"), "w", newline="") as f:
    w = csv.writer(f)
    w.writerow(["mesh", "level", "auto_level", "input", "auto_method", "auto", "rule_lambda", "rule"] + [f"lambda_{g:g}" for g in GRID])
    w.writerows(rows)
gm = lambda xs: math.exp(sum(math.log(x) for x in xs) / len(xs))  # noqa: E731
lines = ["# bnf-global's lambda at low noise in the smooth regime", "",
         "Made by `OMP_NUM_THREADS=1 python3 scripts/smooth-regime-lambda-study.py` (lambda.csv: MSAE in rad^2). "
         "Meshes as in README.md (six organic shared clean meshes outside auto's held-out set); "
         "`md.add_noise(V, F, level, seed=1)` along the normals (level 0: the clean mesh itself); "
         "bnf-global at sigma-s 1 with ASO's vertex stage (Zhang et al. 2018, 30 iterations), as auto runs it. 'auto level' is the noise level auto "
         f"works with; 'rule' runs lambda = {C:g} / auto level within [{LO:g}, {HI:g}]; 'auto' is "
         "`md.denoise(N, F)` at the commit that ran the study. MSAE x 1e-3 rad^2.", "",
         "| mesh | level | auto level | input | auto (method) | lambda 0.05 | rule lambda | rule | best of the grid (lambda) |",
         "|---|---|---|---|---|---|---|---|---|"]
for r in rows:
    best = min(range(len(GRID)), key=lambda i: r[8 + i])
    lines.append(f"| {r[0]} | {r[1]:g} | {r[2]:.3f} | {1e3 * r[3]:.2f} | {1e3 * r[5]:.2f} ({r[4]}) | "
                 f"{1e3 * r[8]:.2f} | {r[6]:.3f} | {1e3 * r[7]:.2f} | {1e3 * r[8 + best]:.2f} ({GRID[best]:g}) |")
lines += ["", "Geometric means over the six meshes per level, as ratios to the grid's best:", "",
          "| level | lambda 0.05 | rule |", "|---|---|---|"]
for level in LEVELS:
    sel = [r for r in rows if r[1] == level]
    best = [min(r[8:]) for r in sel]
    lines.append(f"| {level:g} | {gm([r[8] / b for r, b in zip(sel, best)]):.2f} | {gm([r[7] / b for r, b in zip(sel, best)]):.2f} |")
with open(os.path.join(out, "lambda.md"), "w") as f:
    f.write("\n".join(lines) + "\n")
