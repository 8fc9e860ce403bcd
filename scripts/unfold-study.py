#!/usr/bin/env python3
"""The fold repair (parameter unfold, docs/methods/unfold.md) on seeded noise: auto with
unfold off / output / both / new, on every clean mesh of ../shared/data/clean, along the normals
and in random directions; 'auto' is the mode auto picks itself (both where the noise reads
tangential, else new; its reason names it). Writes docs/results/unfold/unfold.csv and prints the
Markdown table and summary of docs/results/unfold/README.md.
Usage: PYTHONPATH=build/python OMP_NUM_THREADS=1 python3 scripts/unfold-study.py [DATA_DIR]
[--part K/N]: only every N-th mesh from the K-th (0-based), into unfold.partK.csv, no table (run the
N parts side by side, then with --merge N to join them and print the table)."""
import csv
import math
import os
import sys

import meshdenoise as md

args = sys.argv[1:]
option = lambda flag: args[args.index(flag) + 1] if flag in args else None
part, merge = option("--part"), option("--merge")
positional = [a for i, a in enumerate(args) if not a.startswith("--") and
              (i == 0 or not args[i - 1].startswith("--"))]
data = positional[0] if positional else "../shared/data"
clean_dir = os.path.join(data, "clean")
out = "docs/results/unfold"
cases = [("normal", 0.2), ("normal", 0.4), ("random", 0.2), ("random", 0.3), ("random", 0.5)]
modes = ["off", "output", "both", "new"]
real = ("level", "input", "off", "output", "both", "new", "auto")
rows = []
names = sorted(n for n in os.listdir(clean_dir) if n.endswith((".obj", ".off", ".ply")))
if part:
    k, n = map(int, part.split("/"))
    names = names[k::n]
if merge:
    names = []
    for k in range(int(merge)):
        with open(os.path.join(out, f"unfold.part{k}.csv")) as f:
            for r in csv.DictReader(f):
                rows.append({c: (float(v) if c in real else v)
                             for c, v in r.items()})
    rows.sort(key=lambda r: (r["mesh"], r["direction"], r["level"]))
for name in names:
    clean = md.read(os.path.join(clean_dir, name))
    for direction, level in cases:
        V = md.add_noise(clean.V, clean.F, level, direction=direction, seed=1)
        row = {"mesh": name.rsplit(".", 1)[0], "direction": direction, "level": level,
               "input": md.msae(V, clean.F, clean.V)}
        for mode in modes:
            r = md.denoise(V, clean.F, unfold=mode)
            row[mode] = md.msae(r.V, clean.F, clean.V)
            row["method_" + mode] = r.method
            if mode == "off":  # auto's own mode, named at the end of its reason
                row["auto_mode"] = r.auto["reason"].rsplit("; unfold ", 1)[1].split(";")[0]
            rep = r.unfold_input or {}
            row["folded_input"] = rep.get("folded_faces", row.get("folded_input", 0))
            if r.unfold_output:
                row["folded_" + mode] = r.unfold_output["folded_faces"]
                row["left_" + mode] = r.unfold_output["folded_faces_left"]
        row["auto"] = row[row["auto_mode"]]
        rows.append(row)
        print(row, file=sys.stderr, flush=True)
os.makedirs(out, exist_ok=True)
fields = ["mesh", "direction", "level", "input"] + [f"{c}{m}" for m in modes
                                                   for c in ("", "method_", "folded_", "left_")]
fields.insert(4, "folded_input")
fields += ["auto_mode", "auto"]
name = f"unfold.part{part.split('/')[0]}.csv" if part else "unfold.csv"
with open(os.path.join(out, name), "w", newline="") as f:
    w = csv.DictWriter(f, fieldnames=[c for c in fields if not c.endswith("off") or c in ("off", "method_off")])
    w.writeheader()
    w.writerows(rows)
if part:
    sys.exit(0)

print("| mesh | noise | input | off | output | both | new | auto's mode | output / off | both / off "
      "| new / off | auto / off | folded (output: found / left) |")
print("|---|---|---|---|---|---|---|---|---|---|---|---|---|")
for r in rows:
    print(f"| {r['mesh']} | {r['direction']} {r['level']} | {1e3 * r['input']:.3g} | {1e3 * r['off']:.3g} "
          f"| {1e3 * r['output']:.3g} | {1e3 * r['both']:.3g} | {1e3 * r['new']:.3g} | {r['auto_mode']} "
          f"| {r['output'] / r['off']:.2f} | {r['both'] / r['off']:.2f} | {r['new'] / r['off']:.2f} "
          f"| {r['auto'] / r['off']:.2f} | {r.get('folded_output') or 0} / {r.get('left_output') or 0} |")
print()
print("| noise | inputs | auto's mode | " + " | ".join(
    f"{m} / off: geometric mean | worst | better by > 5% | worse by > 5%" for m in ("output", "both", "new", "auto")) + " |")
print("|---|---|---|" + "---|" * 16)
for direction, level in cases:
    sel = [r for r in rows if r["direction"] == direction and r["level"] == level]
    cells = []
    for mode in ("output", "both", "new", "auto"):
        q = [r[mode] / r["off"] for r in sel]
        g = math.exp(sum(math.log(x) for x in q) / len(q))
        cells += [f"{g:.3f}", f"{max(q):.2f}", str(sum(x < 0.95 for x in q)), str(sum(x > 1.05 for x in q))]
    picks = ", ".join(f"{m} {sum(r['auto_mode'] == m for r in sel)}" for m in ("both", "new"))
    print(f"| {direction} {level} | {len(sel)} | {picks} | " + " | ".join(cells) + " |")
