"""Score variants of the method level recomputed from auto_select output (--truth all, so every
candidate's whole-mesh MSAE is known; the re-noise MSAEs against each stand-in are in
renoise_by_stand_in). Prints, per variant, the geometric mean of the chosen candidate's MSAE over
that of today's choice (ASO's five, the rule's stand-in, w 0.5), the worst ratio, and how many
inputs got worse by more than 5 % / better by more than 5 %.
  python3 variants.py FILE.csv...   (files of bench/auto_select at de64ca1: --methods all)
Variants: CANDIDATES/STAND-INS; 2st = today's ASO winner first, then it against the other
methods' candidates; aso = the five ASO results as stand-ins, ss = rule-sharp's and
rule-smooth's, every = every candidate's, rule = the rule's; all = ASO's five, RHM's three,
bnf-global; rhm = without bnf-global."""
import csv, math, sys
from collections import OrderedDict

ASO = ["rule", "rule-sharp", "rule-smooth", "cad", "smooth"]


def load(paths):
    d = OrderedDict()
    for p in paths:
        for r in csv.DictReader(open(p)):
            c = d.setdefault(r["input"], OrderedDict())
            by = dict(kv.split("=") for kv in r["renoise_by_stand_in"].split(";"))
            c[r["candidate"]] = {"corr": float(r["correlation"]), "msae": float(r["msae"]),
                                 "by": {k: float(v) for k, v in by.items()}}
    return d


def choose(C, cands, stand, w=0.5):
    sc = {}
    for k in cands:
        lr = sum(math.log(C[k]["by"][s] / min(C[j]["by"][s] for j in cands)) for s in stand)
        sc[k] = math.exp(lr / len(stand) + w * C[k]["corr"])
    return min(cands, key=lambda k: sc[k])


def two(C, others, stand):
    return choose(C, [choose(C, ASO, ["rule"])] + others, stand)


def main():
    d = {k: C for k, C in load(sys.argv[1:]).items() if len(C) == 9}
    allc = list(next(iter(d.values())).keys())
    rhm, others = [k for k in allc if k != "bnf-global"], allc[5:]
    ss = ["rule-sharp", "rule-smooth"]
    V = OrderedDict([
        ("today", lambda C: choose(C, ASO, ["rule"])),
        ("aso/every", lambda C: choose(C, ASO, ASO)),
        ("all/rule", lambda C: choose(C, allc, ["rule"])),
        ("all/every", lambda C: choose(C, allc, allc)),
        ("all/aso", lambda C: choose(C, allc, ASO)),
        ("all/ss", lambda C: choose(C, allc, ss)),
        ("rhm/aso", lambda C: choose(C, rhm, ASO)),
        ("rhm/rule", lambda C: choose(C, rhm, ["rule"])),
        ("2st-all/aso", lambda C: two(C, others, ASO)),
        ("2st-rhm/aso (landed)", lambda C: two(C, others[:3], ASO)),
        ("2st-rhm/ss", lambda C: two(C, others[:3], ss)),
    ])
    print(f"{len(d)} inputs")
    for n, f in V.items():
        try:
            f(next(iter(d.values())))
        except KeyError:  # a stand-in these files lack (--stand-in aso has no RHM results)
            continue
        l = [math.log(C[f(C)]["msae"] / C[V["today"](C)]["msae"]) for C in d.values()]
        print(f"{n:22s} {math.exp(sum(l) / len(l)):.3f}  worst {math.exp(max(l)):.2f}  "
              f"worse {sum(x > math.log(1.05) for x in l)}  better {sum(x < math.log(0.95) for x in l)}")


if __name__ == "__main__":
    main()
