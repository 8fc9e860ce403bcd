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


def cut(part, whole):
    n = sum(k in part for k in whole)
    return "" if n == len(whole) else f", stopped after the first {n} for time"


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
       f"scripts/auto-results.sh in its order{cut(on, off)}; `bash scripts/auto-results.sh build "
       "margin-auto`). With the "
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


def spread(path):
    """input -> (auto row, neighbour rows) of a spread stage CSV."""
    by = {}
    if os.path.exists(path):
        for r in csv.DictReader(open(path)):
            if r.get("msae_input"):
                by.setdefault((r["mesh"], r["input"], r["level"], r["seed"]), []).append(r)
    return {k: (v[0], v[1:]) for k, v in by.items() if v[0]["setting"] == "auto"}


s_off, s_on = spread(f"{d}/spread.csv"), spread(f"{d}/margin/spread-margin.csv")
if s_on:
    out += ["", "## Around the choice", "",
            "The spread stage's 8 neighbours (scripts/auto-results.sh `spread`: ASO's alpha and "
            "sigma or RHM's radius and sigma-s x 0.8 / 1 / 1.25) of the choice without the margin "
            "(`../spread.csv`) and with it (`spread-margin.csv`: the same settings with `--select "
            f"select-rhm-margin=1.25`, `bash scripts/auto-results.sh build margin`{cut(s_on, s_off)}). "
            "worst / auto: the worst neighbour's MSAE "
            "over the choice's.", "",
            "| input | margin off: choice, MSAE, worst neighbour (worst / auto) | margin 1.25: choice, "
            "MSAE, worst neighbour (worst / auto) |", "|---|---|---|"]
    worst = {0: [], 1: []}
    for k, (a, nb) in s_on.items():
        cells = []
        for table in (s_off, s_on):
            if k not in table:
                cells.append("–")
                continue
            a0, n0 = table[k]
            m = float(a0["msae"])
            w = max(n0, key=lambda r: float(r["msae"]))
            worst[len(cells)].append(float(w["msae"]) / m)
            cells.append(f"{chosen(a0)}, {1e3 * m:.3g}, {1e3 * float(w['msae']):.3g} at "
                         f"{w['chosen'].replace(' iterations=100', '').replace(' iterations=70', '')} "
                         f"({float(w['msae']) / m:.2f})")
        out.append(f"| {name(k)} | {cells[0]} | {cells[1]} |")
    if worst[0] and worst[1]:
        med = lambda x: sorted(x)[len(x) // 2]
        out += ["", f"Worst neighbour / choice over these {len(worst[1])} inputs: margin off median "
                f"{med(worst[0]):.2f}, largest {max(worst[0]):.2f}; margin 1.25 median "
                f"{med(worst[1]):.2f}, largest {max(worst[1]):.2f}."]
open(f"{d}/margin/README.md", "w").write("\n".join(out) + "\n")
