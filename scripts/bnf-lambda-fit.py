#!/usr/bin/env python3
"""The fit of auto's smooth-regime lambda rule (kSmoothBnfGlobal in src/select_options.cpp):
lambda = c (1 + b min(q, q_max)) / level, within [0.05, 0.7], q = detail_share / (1 -
detail_share), on the grid of docs/results/studies/bnf-lambda/lambda.jsonl (written by
scripts/bnf-lambda-study.py: ten organic meshes, normal noise 0.05 / 0.1 / 0.2 and random 0.2,
seed 1; MSAE in rad^2 per lambda). The estimate (noise_level, detail_share) is read afresh with
md.info on the same seeded inputs; MSAE between the grid's lambdas is interpolated log-linearly.
Prints, against the study's rule (0.006 / level on the estimate of its time), the geometric mean
of the MSAE ratio for the per-input best, for c / level alone and for the full form: fitted on
all 40 inputs, and leave-one-mesh-out (fit on nine meshes, score on the tenth).
Usage: PYTHONPATH=build/python python3 scripts/bnf-lambda-fit.py [DATA_DIR]"""
import json
import math
import os
import sys

import numpy as np

import meshdenoise as md

data = sys.argv[1] if len(sys.argv) > 1 else "../shared/data"
rows = [json.loads(l) for l in open("docs/results/studies/bnf-lambda/lambda.jsonl")]
est, meshes = {}, {}
for r in rows:
    if r["mesh"] not in meshes:
        folder = os.path.join(data, "clean")
        name = next(f for f in os.listdir(folder) if f.rsplit(".", 1)[0] == r["mesh"])
        meshes[r["mesh"]] = md.read(os.path.join(folder, name))
    c = meshes[r["mesh"]]
    i = md.info(md.add_noise(c.V, c.F, r["level"], direction=r["direction"], seed=1), c.F)
    est[id(r)] = (i["noise_level"], i["detail_share"])


def msae_at(r, lam):
    g = np.array(r["grid"])
    lam = min(max(lam, g[0, 0]), g[-1, 0])
    return math.exp(np.interp(math.log(lam), np.log(g[:, 0]), np.log(g[:, 1])))


def rule(p, r):
    c, b, cap = p
    level, share = est[id(r)]
    q = cap if share >= cap / (1 + cap) else share / (1 - share)
    return min(max(c * (1 + b * q) / max(level, 1e-12), 0.05), 0.7)


def log_ratios(p, rs):
    return [math.log(msae_at(r, rule(p, r)) / r["rule"]) for r in rs]


def report(label, grid):
    score = lambda p, rs: np.mean(log_ratios(p, rs))
    best = min(grid, key=lambda p: score(p, rows))
    loo = []
    for m in sorted(meshes):
        train = [r for r in rows if r["mesh"] != m]
        p = min(grid, key=lambda p: score(p, train))
        loo += log_ratios(p, [r for r in rows if r["mesh"] == m])
    print(f"{label}: fitted on all {best} {math.exp(score(best, rows)):.3f}x "
          f"(worst {math.exp(max(log_ratios(best, rows))):.2f}x), "
          f"leave-one-mesh-out {math.exp(np.mean(loo)):.3f}x (worst {math.exp(max(loo)):.2f}x)")


oracle = np.mean([math.log(min(g[1] for g in r["grid"]) / r["rule"]) for r in rows])
print(f"per-input best lambda: {math.exp(oracle):.3f}x the study's rule")
cs = [0.005, 0.006, 0.007, 0.008, 0.009, 0.01, 0.012]
report("c / level", [(c, 0, 1) for c in cs])
report("c (1 + b min(q, q_max)) / level",
       [(c, b, cap) for c in cs for b in [0.5, 1, 2, 4, 8] for cap in [0.5, 1, 2, 3, 5, 10]])
p = (0.007, 4.0, 2.0)  # the point taken: within 0.3 % of the best mean, a smaller worst case
print(f"kSmoothBnfGlobal's {p}: {math.exp(np.mean(log_ratios(p, rows))):.3f}x, "
      f"worst {math.exp(max(log_ratios(p, rows))):.2f}x")
