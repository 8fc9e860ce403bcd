#!/usr/bin/env python3
"""docs/results/auto/margin/README.md: auto's method level with and without the RHM margin
(SelectOptions::rhm_margin 1.25) on the held-out inputs, from ../auto.csv (margin off, the
default), auto-margin.csv (`auto_eval --select select-rhm-margin=1.25 --setting auto`, same
inputs) and ../presets.csv. Usage: margin-report.py DIR (docs/results/auto)"""
import csv
import math
import os
import sys

d = sys.argv[1]


def read(path):
    if not os.path.exists(path):
        return {}
    return {(r["mesh"], r["input"], r["level"], r["seed"]): r
            for r in csv.DictReader(open(path)) if r.get("msae_input")}


off, on = read(f"{d}/auto.csv"), read(f"{d}/margin/auto-margin.csv")


def chosen(r):
    c = r["chosen"].replace(" iterations=100", "").replace(" iterations=70", "")
    return f"{r['method']}: {c}"


def name(k):
    mesh, kind, level, seed = k
    return f"{mesh}-{level} (pair)" if kind == "pair" else f"{mesh} {level} seed {seed}"


out = ["# The RHM margin (SelectOptions::rhm_margin), measured", "",
       "auto with the margin off (the default, `../auto.csv`) and with `select-rhm-margin` 1.25 "
       "(`auto-margin.csv` here: `build/bench/auto_eval ../shared/data --inputs ... --select "
       "select-rhm-margin=1.25 --setting auto`, one OpenMP thread, the inputs of "
       "scripts/auto-results.sh in its order, stopped after the first 21 for time). With the "
       "margin the method level also tries RHM at sigma-s 0.8 (radius 2 and 3) and judges every "
       "RHM contender by the worse of its score and that of sigma-s x 1.25. MSAE x 1e-3 rad^2. "
       "Made by `python3 scripts/margin-report.py docs/results/auto`.", "",
       "| input | est. | margin off | margin 1.25 | on / off |", "|---|---|---|---|---|"]
ratios = []
for k, r in off.items():
    if k not in on:
        continue
    a, b = float(r["msae"]), float(on[k]["msae"])
    ratios.append(b / a)
    out.append(f"| {name(k)} | {float(r['noise_level']):.3f} | {1e3 * a:.3g} ({chosen(r)}) | "
               f"{1e3 * b:.3g} ({chosen(on[k])}) | {b / a:.2f} |")
if ratios:
    gm = math.exp(sum(map(math.log, ratios)) / len(ratios))
    out += ["", f"Geometric mean of on / off over {len(ratios)} inputs: {gm:.3f}; better by more "
            f"than 5 %: {sum(x < 0.95 for x in ratios)}, worse by more than 5 %: "
            f"{sum(x > 1.05 for x in ratios)}."]
open(f"{d}/margin/README.md", "w").write("\n".join(out) + "\n")
