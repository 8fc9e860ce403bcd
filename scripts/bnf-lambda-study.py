#!/usr/bin/env python3
"""bnf-global's lambda in auto's smooth regime (docs/methods/auto.md, "Limits"): per input, the
MSAE over a lambda grid (sigma-s 1, ASO's vertex stage, as auto runs it), the rule's lambda
(0.006 / estimated level within [0.05, 0.7]) and the lambda that Monte-Carlo SURE of the vertex
positions picks on the whole mesh (perturbation 0.3 s along preset smooth's vertex normals, s the
estimated noise deviation in mesh units). Ten organic shared clean meshes, normal noise 0.05 /
0.1 / 0.2 and random 0.2, seed 1. Writes docs/results/studies/bnf-lambda/lambda.jsonl and prints
the summary. Usage: PYTHONPATH=build/python python3 scripts/bnf-lambda-study.py [DATA_DIR]
[--part K/N] (the N parts side by side, then --merge N); --summary prints the summary of the
lambda.jsonl there"""
import glob
import json
import math
import os
import sys

import numpy as np

import meshdenoise as md

args = sys.argv[1:]
opt = lambda f: args[args.index(f) + 1] if f in args else None
part, merge = opt("--part"), opt("--merge")
summary = "--summary" in args
pos = [a for i, a in enumerate(args) if not a.startswith("--") and (i == 0 or not args[i - 1].startswith("--"))]
data = pos[0] if pos else "../shared/data"
out = "docs/results/studies/bnf-lambda"
lams = [0.03, 0.05, 0.07, 0.1, 0.15, 0.2, 0.3, 0.5, 0.7]
meshes = ["ChineseDragon-10kv.off", "gargoyle.off", "man.off", "bunny.obj", "nicolo.obj",
          "bear.off", "camel.off", "lion-head.off", "diplodocus.off", "mannequin-devil.off"]
cases = [(m, d, l) for m in meshes for d, l in [("normal", 0.05), ("normal", 0.1), ("normal", 0.2),
                                                  ("random", 0.2)]]
params = lambda lam: {"lambda": lam, "sigma_s": 1, "vertex_update": "zhang", "vertex_iterations": 30}


def vertex_normals(V, F):
    x = np.cross(V[F[:, 1]] - V[F[:, 0]], V[F[:, 2]] - V[F[:, 0]])
    N = np.zeros_like(V)
    for c in range(3):
        np.add.at(N, F[:, c], x)
    return N / np.maximum(np.linalg.norm(N, axis=1), 1e-300)[:, None]


os.makedirs(out, exist_ok=True)
if not merge and not summary:
    k, n = map(int, (part or "0/1").split("/"))
    with open(os.path.join(out, f"lambda.part{k}.jsonl" if part else "lambda.jsonl"), "w") as f:
        for m, d, l in cases[k::n]:
            c = md.read(os.path.join(data, "clean", m))
            y = md.add_noise(c.V, c.F, l, direction=d, seed=1)
            info = md.info(y, c.F)
            level, s = info["noise_level"], info["noise_level"] * info["mean_edge_length"]
            rng = np.random.default_rng(5)
            b = vertex_normals(md.denoise(y, c.F, method="aso", preset="smooth").V, c.F)
            b *= rng.choice([-1, 1], size=(len(y), 1))
            grid = []
            for lam in lams:
                f0 = md.denoise(y, c.F, method="bnf-global", **params(lam)).V
                f1 = md.denoise(y + 0.3 * s * b, c.F, method="bnf-global", **params(lam)).V
                div = np.sum(b * (f1 - f0)) / (0.3 * s)
                sure = (np.sum((y - f0) ** 2) - len(y) * s * s + 2 * s * s * div) / (len(y) * s * s)
                grid.append([lam, md.msae(f0, c.F, c.V), sure])
            rule = min(max(0.006 / level, 0.05), 0.7)
            row = {"mesh": m.rsplit(".", 1)[0], "direction": d, "level": l, "estimate": level,
                   "input": md.msae(y, c.F, c.V), "rule_lambda": rule,
                   "rule": md.msae(md.denoise(y, c.F, method="bnf-global", **params(rule)).V, c.F, c.V),
                   "grid": grid}
            print(json.dumps(row), file=f, flush=True)
            print(m, d, l, file=sys.stderr, flush=True)
    if part:
        sys.exit(0)
files = sorted(glob.glob(os.path.join(out, "lambda.part*.jsonl"))) if merge else [os.path.join(out, "lambda.jsonl")]
if merge and len(files) != int(merge):
    sys.exit(f"--merge {merge}: found {len(files)} part files in {out}")
rows = [json.loads(line) for name in files for line in open(name)]
if merge:
    with open(os.path.join(out, "lambda.jsonl"), "w") as f:
        for r in rows:
            print(json.dumps(r), file=f)
    for name in files:
        os.remove(name)
g = lambda xs: math.exp(sum(map(math.log, xs)) / len(xs))
best = [min(r["grid"], key=lambda t: t[1])[1] / r["rule"] for r in rows]
sure = [min(r["grid"], key=lambda t: t[2])[1] / r["rule"] for r in rows]
print(f"{len(rows)} inputs; x the MSAE at the rule's lambda (geometric mean, worst, best):")
print(f"  best lambda of the grid per input: {g(best):.3f} {max(best):.3f} {min(best):.3f}")
print(f"  SURE's pick on the whole grid:     {g(sure):.3f} {max(sure):.3f} {min(sure):.3f}")
for cap in (1.5, 2.0, 3.0):
    near = []
    for r in rows:
        cand = [t for t in r["grid"] if 0.6 * r["rule_lambda"] <= t[0] <= cap * r["rule_lambda"] + 1e-12]
        near.append(min(cand or r["grid"], key=lambda t: t[2])[1] / r["rule"])
    print(f"  SURE within [0.6, {cap}] x the rule's: {g(near):.3f} {max(near):.3f} {min(near):.3f}")
worse = [r["mesh"] + f" {r['direction']} {r['level']}" for r in rows if r["rule"] > r["input"]]
print(f"  rule worse than the input: {', '.join(worse) or 'none'}")
