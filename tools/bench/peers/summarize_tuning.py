#!/usr/bin/python3
"""One table of the peers manifest's tuning: per case and method, the defaults beside the best
point over all tuning passes (docs/results/peers/{.,extend,extend3,coverage,coverage-ext*}/summary.csv
and results.csv).

    summarize_tuning.py docs/results/peers > docs/results/peers/tuned-summary.md
"""
import collections
import csv
import os
import sys

# report folder -> {experiment: the case it tunes}
PASSES = [(".", {"tuned": "tuned", "tuned-block": "tuned-block", "impulsive": "impulsive"}),
          ("extend", {"extend": "tuned", "extend-block": "tuned-block"}),
          ("extend3", {"extend3": "tuned", "extend3-block": "tuned-block", "extend3-impulsive": "impulsive"}),
          ("coverage", {"tuned-organic": "organic", "tuned-organic-bunny": "organic",
                        "tuned-random": "random"}),
          ("coverage-ext", {"ext-organic": "organic", "ext-organic-bunny": "organic",
                            "ext-random": "random"}),
          ("coverage-ext2", {"ext2-organic": "organic", "ext2-organic-bunny": "organic"})]
# Method-group suffixes of the passes' grids (longest first where one is a prefix of another).
SUFFIXES = ("-grid", "-ext3", "-ext", "-org3", "-org2", "-org", "-rnd2", "-rnd")


def level(row):
    """The noise level as printed ("published" for the published pairs)."""
    try:
        return "%g" % round(float(row["level"]), 3)
    except ValueError:
        return row["level"]


def main(root):
    points, base, cpu = collections.defaultdict(list), {}, {}
    for n, (sub, exps) in enumerate(PASSES):
        d = os.path.join(root, sub)
        if not os.path.isdir(d):
            continue
        for r in csv.DictReader(open(os.path.join(d, "results.csv"))):
            cpu[(n, r["experiment"], r["mesh"], level(r), r["direction"],
                 r["label"])] = float(r["cpu_seconds"])
        for r in csv.DictReader(open(os.path.join(d, "summary.csv"))):
            # A grid point with a failed run (a peer's own error) has no mean to rank.
            if (r["experiment"] not in exps or r["msae_mean"] in ("", "null")
                    or r.get("failed", "0") not in ("", "0")):
                continue
            group = r["label"].split(" ")[0]
            for suffix in SUFFIXES:
                if group.endswith(suffix):
                    group = group[:-len(suffix)]
                    break
            key = (exps[r["experiment"]], r["mesh"], level(r), group,
                   r.get("direction", "normal"))
            entry = (float(r["msae_mean"]), n, r, cpu[(n, r["experiment"], r["mesh"],
                                                       level(r), r["direction"],
                                                       r["label"])])
            if " " in r["label"]:
                points[key].append(entry)
            elif key not in base:
                base[key] = entry

    def cell(e):
        r = e[2]
        return "%.3g | %.3g | %.3g (%.2g)" % (float(r["msae_mean"]) * 1e3,
                                             float(r["ev2_bbox_mean"]) * 1e3,
                                             float(r["seconds_mean"]), e[3])

    print("# Tuning, all passes: defaults beside the best grid point\n")
    print("Made by `tools/bench/peers/summarize_tuning.py docs/results/peers` from the reports of this "
          "folder. MSAE x 1e-3 rad^2, E_v,2 / bounding-box diagonal x 1e-3, wall seconds (CPU "
          "seconds) of the filter call; seed 1 (the published pairs: noise as published); 'pass' is "
          "the tuning pass (1: README.md, 2: extend/, 3: extend3/, 4: coverage/, 5: coverage-ext/, 6: coverage-ext2/) "
          "whose grid point won.\n")
    print("| case | method | defaults: MSAE | E_v,2 | s (CPU s) | tuned: MSAE | E_v,2 | s (CPU s) | "
          "tuned parameters (pass) |")
    print("|---|---|---|---|---|---|---|---|---|")
    for key in base:
        if key not in points:
            continue
        best = min(points[key], key=lambda e: e[0])
        name = {"tuned-block": "block 0.4", "impulsive": "fandisk impulsive (10%, 1.0)"}.get(
            key[0], key[1].replace("pairs/", "") + " (pair)" if key[1].startswith("pairs/")
            else "%s %s" % (key[1], key[2]))
        if key[4] == "random":
            name += " random"
        params = best[2]["label"].split(" ", 1)[1]
        print("| %s | %s | %s | %s | %s (%d) |" % (name, key[3], cell(base[key]), cell(best), params,
                                                   best[1] + 1))


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "docs/results/peers")
