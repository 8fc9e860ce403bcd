"""The method-level table of README.md: per held-out input, auto before (main's auto.csv) and after
(../auto.csv, this branch), the better preset (../presets.csv), ASO's ground-truth-tuned grid
optimum (../tuned.csv) and, where docs/results/peers/tuned-summary.md has the same input, tuned
ASO, tuned RHM and the best tuned peer (CGAL, Open3D, VTK, MeshLab). MSAE x 1e-3 rad^2.
Usage: python3 table.py (from this folder)."""
import csv, math, re
from collections import defaultdict

def read(p):
    return list(csv.DictReader(open(p)))

def key(r):
    return (r["mesh"], r["input"], r["level"], r["seed"])

def label(k):
    m, kind, level, seed = k
    return f"{m}-{level} (pair)" if kind == "pair" else f"{m} {level} seed {seed}"

before = {key(r): r for r in read("auto-before.csv")}
after = {key(r): r for r in read("../auto.csv")}
presets = defaultdict(dict)
for r in read("../presets.csv"):
    presets[key(r)][r["setting"]] = float(r["msae"])
tuned = defaultdict(lambda: math.inf)
for r in read("../tuned.csv") + read("../presets.csv"):
    if key(r) in {key(t) for t in read("../tuned.csv")}:
        tuned[key(r)] = min(tuned[key(r)], float(r["msae"]))
# tuned-summary.md rows: | case | method | defaults ... | tuned MSAE | ...
ours = {"ASO", "RHM", "TV", "L0", "LocalBF", "GlobalBF"}
peers = defaultdict(dict)
for line in open("../../peers/tuned-summary.md"):
    cells = [c.strip() for c in line.split("|")[1:-1]]
    if len(cells) < 8 or not re.match(r"^[\d.]+$", cells[5]):
        continue
    peers[cells[0]][cells[1]] = float(cells[5])
case_of = {("fandisk", "noise", "0.4", "1"): "fandisk 0.4", ("fandisk", "noise", "0.7", "1"): "fandisk 0.7",
           ("block", "noise", "0.4", "1"): "block 0.4", ("bunny", "noise", "0.4", "1"): "bunny 0.4",
           ("bunny", "pair", "0.2", "0"): "bunny-0.2 (pair)", ("nicolo", "pair", "0.2", "0"): "nicolo-0.2 (pair)"}
f = lambda x: "–" if x is None or x == math.inf else f"{x * 1e3:.3g}"
print("| input | est. | auto before | auto after (method: parameters) | after / before | better preset | "
      "tuned ASO (grid) | tuned ASO / RHM (peers bench) | best tuned peer |")
print("|---|---|---|---|---|---|---|---|---|")
logs, band = [], defaultdict(list)
for k in sorted(after, key=lambda k: (float(k[2]), k[0], k[1], k[3])):
    a, b = after[k], before.get(k)
    if b is None:
        continue
    ma, mb = float(a["msae"]), float(b["msae"])
    best_preset = min(presets[k].values())
    case = case_of.get(k)
    p = peers.get(case, {})
    peer = min(((v, m) for m, v in p.items() if m not in ours), default=None)
    tp = f"{p['ASO']:.3g} / {p['RHM']:.3g}" if p else "–"
    pe = f"{peer[0]:.3g} ({peer[1]})" if peer else "–"
    ch = a["chosen"].replace(" iterations=70", "").replace(" iterations=100", "")
    r = ma / mb
    logs.append(math.log(r)); band[a["level"]].append(math.log(r))
    print(f"| {label(k)} | {float(a['noise_level']):.3f} | {f(mb)} | {f(ma)} ({a['method']}: {ch}) | "
          f"{r:.2f}{'*' if r > 1.05 else ''} | {f(best_preset)} | {f(tuned.get(k))} | {tp} | {pe} |")
print()
print(f"Geometric mean of after / before over {len(logs)} inputs: {math.exp(sum(logs) / len(logs)):.3f}; "
      f"better by more than 5 %: {sum(x < math.log(0.95) for x in logs)}, worse by more than 5 % (*): "
      f"{sum(x > math.log(1.05) for x in logs)}.")
for lv in sorted(band, key=float):
    s = band[lv]
    print(f"- noise {lv}: {len(s)} inputs, geometric mean {math.exp(sum(s) / len(s)):.3f}, "
          f"best {math.exp(min(s)):.2f}, worst {math.exp(max(s)):.2f}")
