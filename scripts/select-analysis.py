#!/usr/bin/env python3
"""docs/results/auto/select/README.md tables: how often each way of scoring select_aso_options'
candidates without ground truth picks a good one, on the training corpus (against the corpus's
6 x 4 grid optimum, docs/results/auto/corpus/corpus-aso.csv) and on the held-out inputs (against
docs/results/auto/{presets,rule,tuned}.csv). Input: bench/auto_select CSVs.
Usage: select-analysis.py RESULTS_AUTO_DIR"""
import csv
import math
import sys
from collections import OrderedDict, defaultdict

CRITERIA = {
    # name: score of a candidate row (smallest wins)
    "rule alone": None,
    "renoise": lambda r: float(r["renoise_msae"]),
    "renoise x exp(0.25 corr)": lambda r: float(r["renoise_msae"]) * math.exp(0.25 * float(r["correlation"])),
    "renoise x exp(0.5 corr)": lambda r: float(r["renoise_msae"]) * math.exp(0.5 * float(r["correlation"])),
    "renoise x exp(1 corr)": lambda r: float(r["renoise_msae"]) * math.exp(1.0 * float(r["correlation"])),
    "discrepancy abs(log d) + corr": lambda r: abs(math.log(max(float(r["discrepancy"]), 1e-12))) + float(r["correlation"]),
    "discrepancy abs(log d)": lambda r: abs(math.log(max(float(r["discrepancy"]), 1e-12))),
}
SETS = {"rule, cad, smooth": ["rule", "cad", "smooth"],
        "rule, rule-sharp, rule-smooth, cad, smooth": ["rule", "rule-sharp", "rule-smooth", "cad", "smooth"]}


def read(path):
    by = OrderedDict()
    for r in csv.DictReader(open(path)):
        by.setdefault(r["input"], {})[r["candidate"]] = r
    return by


def gm(v):
    return math.exp(sum(map(math.log, v)) / len(v))


def pick(c, names, crit):
    f = CRITERIA[crit]
    if f is None or "discrepancy" in crit and "discrepancy" not in c["rule"]:
        return "rule" if f is None else None
    return min(names, key=lambda n: f(c[n]))


def table(inputs, truth_of, reference_of, names, ref_label):
    out = [f"| criterion | within 1.05 x min(cad, smooth) | geometric mean / min(cad, smooth) | "
           f"worst | within 1.10 x {ref_label} | geometric mean / {ref_label} |", "|---|---|---|---|---|---|"]
    for crit in CRITERIA:
        a, b = [], []
        for inp, c in inputs.items():
            t = truth_of(inp, c)
            if t is None or any(n not in t for n in names):
                continue
            p = pick(c, names, crit)
            if p is None:
                break
            bp = min(t["cad"], t["smooth"])
            a.append(t[p] / bp)
            ref = reference_of(inp, t)
            if ref:
                b.append(t[p] / ref)
        if not a:
            continue
        out.append(f"| {crit} | {sum(x <= 1.05 for x in a)} of {len(a)} | {gm(a):.3f} | {max(a):.2f} | "
                   f"{sum(x <= 1.10 for x in b)} of {len(b)} | {gm(b):.3f} |")
    return out


def stand_in_table(d, grid):
    """corpus-stand-ins.csv (--stand-in every): the re-noise score against each candidate's
    result as the stand-in; subsets of stand-ins combined as select_aso_options does."""
    names = SETS["rule, rule-sharp, rule-smooth, cad, smooth"]
    inputs = read(f"{d}/select/corpus-stand-ins.csv")
    truth = {}
    for r in csv.DictReader(open(f"{d}/select/corpus.csv")):
        truth.setdefault(r["input"], {})[r["candidate"]] = float(r["msae"])
    out = ["### Corpus (select/corpus-stand-ins.csv): whose result stands for the clean patch", "",
           "Five candidates; each stand-in's re-noise MSAE as a ratio to its best candidate, "
           "combined over the stand-ins by the geometric mean, times exp(w corr) "
           "(`--stand-in every`; the subsets are computed from it).", "",
           "| stand-ins | w | within 1.05 x min(cad, smooth) | geometric mean / min(cad, smooth) | "
           "within 1.10 x grid optimum | geometric mean / grid optimum |", "|---|---|---|---|---|---|"]
    subsets = [("rule",), ("smooth",), ("rule", "smooth"), ("rule", "cad", "smooth"), tuple(names)]
    for g in subsets:
        for w in (0.0, 0.5):
            a, b = [], []
            for inp, c in inputs.items():
                by = {n: dict((kv.split("=")[0], float(kv.split("=")[1]))
                              for kv in c[n]["renoise_by_stand_in"].split(";")) for n in names}
                best = {s: min(by[n][s] for n in names) for s in g}
                p = min(names, key=lambda n: sum(math.log(by[n][s] / best[s]) for s in g) / len(g)
                        + w * float(c[n]["correlation"]))
                t = truth[inp]
                q = inp.split(":")
                ref = min(grid[(q[1], float(q[2]), q[3], float(q[4]), int(q[5]))], *t.values())
                a.append(t[p] / min(t["cad"], t["smooth"]))
                b.append(t[p] / ref)
            out.append(f"| {', '.join(g)} | {w:g} | {sum(x <= 1.05 for x in a)} of {len(a)} | "
                       f"{gm(a):.3f} | {sum(y <= 1.10 for y in b)} of {len(b)} | {gm(b):.3f} |")
    return out + [""]


def main():
    d = sys.argv[1]
    grid = defaultdict(lambda: math.inf)
    for r in csv.DictReader(open(f"{d}/corpus/corpus-aso.csv")):
        k = (r["mesh"], float(r["level"]), r["direction"], float(r["fraction"]), int(r["seed"]))
        grid[k] = min(grid[k], float(r["msae"]))
    out = ["# Choosing ASO's parameters by trying them: which score", "",
           "Generated by `/usr/bin/python3 scripts/select-analysis.py docs/results/auto` from the "
           "CSVs here (bench/auto_select; one OpenMP thread, machine shared with other jobs). "
           "Each input's candidates (select_aso_options: rule; rule-sharp / rule-smooth = the "
           "rule's alpha with preset cad's / smooth's sigma; cad; smooth) are scored without "
           "ground truth on patches of the input (3 patches of 2000 faces; the corpus inputs, "
           "3000 faces or fewer, are tried whole), and the table counts how good the pick is "
           "against the ground truth (MSAE in rad^2 on the whole input).", "",
           "- corpus.csv: the training corpus of docs/methods/auto.md (12 meshes x 8 noise "
           "settings, the seeds of scripts/fit-auto.sh), every candidate's MSAE measured "
           "(`--truth rule,rule-sharp,rule-smooth,cad,smooth`); grid optimum: the best of the "
           "corpus grid (corpus/corpus-aso.csv) and the candidates. The score and its weight "
           "were chosen here.",
           "- heldout.csv: the held-out inputs of docs/results/auto (`--truth rule-sharp,"
           "rule-smooth`; rule, cad and smooth from rule.csv and presets.csv there); tuned: the "
           "best of tuned.csv's grid, the presets and the candidates (10 inputs).",
           "- renoise: MSAE of the candidate on the re-noised stand-in (the rule's result) "
           "against it; corr: the correlation across edges of the normal displacement the "
           "candidate removes from the patch; discrepancy d: the RMS of that displacement over "
           "the estimated noise std. The discrepancy column was computed by the selection code "
           "before it was cut to the landed score (commit 9805e2f removed it); the other columns "
           "are what the landed code computes (bench/auto_select reproduces them).", "",
           "Commands (SPECS: the corpus specs `corpus:MESH:LEVEL:DIRECTION:FRACTION:SEED`, the "
           "held-out specs of scripts/auto-results.sh):", "",
           "    OMP_NUM_THREADS=1 build/bench/auto_select ../shared/data --inputs CORPUS_SPECS "
           "--truth rule,rule-sharp,rule-smooth,cad,smooth > corpus.csv",
           "    OMP_NUM_THREADS=1 build/bench/auto_select ../shared/data --inputs HELDOUT_SPECS "
           "--truth rule-sharp,rule-smooth > heldout.csv",
           "    OMP_NUM_THREADS=1 build/bench/auto_select ../shared/data --inputs CORPUS_SPECS "
           "--stand-in every > corpus-stand-ins.csv", "",
           "Landed: renoise x exp(0.5 corr) with the five candidates, the smallest geometric mean "
           "/ grid optimum on the corpus (the objective the rule itself was fitted by, "
           "scripts/fit-auto.py); three candidates pick within 1.05 of the better preset more "
           "often on the corpus but come out worse against the optimum. Order of events, for "
           "honesty: the held-out rows of the three-candidate scores (heldout.csv's rule, cad, "
           "smooth) were looked at before the five-candidate set was measured and the weight "
           "was set; nothing was fitted to them, and the five-candidate choice follows the "
           "corpus objective, but it was not made blind.", ""]
    for f in ("corpus.csv",):
        inputs = read(f"{d}/select/{f}")

        def truth(inp, c):
            return {n: float(r["msae"]) for n, r in c.items() if float(r["msae"]) >= 0}

        def ref(inp, t):
            p = inp.split(":")
            return min(grid[(p[1], float(p[2]), p[3], float(p[4]), int(p[5]))], *t.values())
        for sname, names in SETS.items():
            out += [f"### Corpus (select/{f}), candidates {sname}", ""]
            out += table(inputs, truth, ref, names, "grid optimum") + [""]
    held = defaultdict(dict)
    tuned = {}

    def spec(r):
        if r["input"] == "pair":
            return f"pair:{r['mesh']}-{float(r['level']):g}"
        return f"noise:{r['mesh']}:{float(r['level']):g}:{r['seed']}"
    for r in csv.DictReader(open(f"{d}/presets.csv")):
        held[spec(r)][r["setting"].split("=")[1]] = float(r["msae"])
    for r in csv.DictReader(open(f"{d}/rule.csv")):
        held[spec(r)]["rule"] = float(r["msae"])
    for r in csv.DictReader(open(f"{d}/tuned.csv")):
        tuned[spec(r)] = min(tuned.get(spec(r), math.inf), float(r["msae"]))
    for f in ("heldout.csv",):
        inputs = read(f"{d}/select/{f}")

        def truth(inp, c):
            t = dict(held[inp])
            for n, r in c.items():
                if float(r["msae"]) >= 0:
                    t[n] = float(r["msae"])
            return t

        def ref(inp, t):
            return min(tuned[inp], *t.values()) if inp in tuned else None
        for sname, names in SETS.items():
            out += [f"### Held out (select/{f}), candidates {sname}", ""]
            out += table(inputs, truth, ref, names, "tuned") + [""]
    out += stand_in_table(d, grid)
    open(f"{d}/select/README.md", "w").write("\n".join(out) + "\n")


if __name__ == "__main__":
    main()
