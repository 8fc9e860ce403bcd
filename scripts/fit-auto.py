#!/usr/bin/env python3
"""Fits one method's auto rule from the training corpus of bench/auto_corpus.

    fit-auto.py CORPUS.csv [--method aso] [--features x,f] [--reference NAME=SETTING]...
                [--exclude MESH,...] [--out DIR]

The rule (src/choose_options.cpp, kRules): for each parameter p of the grid, with
x = log(max(noise_level, 0.02)) and f = feature_score (the estimates, never the true level),
    log p = c0 + cx x + cf f + cxf x f   (cf = 0 unless --features x,f; cxf only with x,f,xf),
clamped to the grid's range. The fit minimises the mean over corpus inputs of
log(MSAE(rule) / MSAE(best grid point)) plus 1e-6 |coefficients|^2, MSAE at the rule's point interpolated multilinearly in
log-parameter space on the grid (log MSAE). It prints the coefficients and a leave-one-mesh-out
table: fit without mesh X, score on X, for every mesh (the interpolated MSAE; bench/auto_eval
measures the real one on held-out meshes). --reference settings (the presets) are compared too.
"""
import csv
import itertools
import math
import sys
from collections import defaultdict

import numpy as np
from scipy.optimize import minimize

FLOOR = 0.02


def arg(name, default=None, many=False):
    vals = [sys.argv[i + 1] for i, a in enumerate(sys.argv) if a == name]
    return vals if many else (vals[-1] if vals else default)


def parse(setting):
    return tuple(sorted(tuple(t.split("=")) for t in setting.split()))


class Corpus:
    def __init__(self, path, method, references, exclude):
        rows = [r for r in csv.DictReader(open(path))
                if r["method"] == method and r["mesh"] not in exclude]
        by_input = defaultdict(dict)
        meta = {}
        for r in rows:
            key = (r["mesh"], r["level"], r["direction"], r["fraction"], r["seed"])
            by_input[key][parse(r["setting"])] = float(r["msae"])
            meta[key] = (float(r["noise_level"]), float(r["feature_score"]))
        settings = defaultdict(int)
        for d in by_input.values():
            for s in d:
                settings[s] += 1
        # The grid: the most common set of keys; per key, the values of the full product.
        keysets = defaultdict(int)
        for s in settings:
            keysets[tuple(k for k, _ in s)] += 1
        self.params = list(max(keysets, key=keysets.get))
        grid = [s for s in settings if tuple(k for k, _ in s) == tuple(self.params)]
        self.axes = []
        for i, p in enumerate(self.params):
            count = defaultdict(int)
            for s in grid:
                count[float(s[i][1])] += 1
            top = max(count.values())
            self.axes.append(sorted(v for v, c in count.items() if c == top))
        points = list(itertools.product(*self.axes))
        self.keys, G, best, ref, X = [], [], [], defaultdict(list), []
        refs = {name: parse(s) for name, s in references}
        for key in sorted(by_input):
            d = by_input[key]
            vals = {tuple(float(v) for _, v in s): m for s, m in d.items()
                    if tuple(k for k, _ in s) == tuple(self.params)}
            if not all(p in vals for p in points) or not all(r in d for r in refs.values()):
                continue  # incomplete input (corpus cut short)
            self.keys.append(key)
            G.append(np.log([vals[p] for p in points]).reshape([len(a) for a in self.axes]))
            best.append(math.log(min(d.values())))
            for name, r in refs.items():
                ref[name].append(math.log(d[r]))
            X.append(meta[key])
        self.G, self.best, self.X = np.array(G), np.array(best), np.array(X)
        self.ref = {k: np.array(v) for k, v in ref.items()}
        self.mesh = np.array([k[0] for k in self.keys])
        self.logaxes = [np.log(a) for a in self.axes]

    def features(self, idx, nf):
        x = np.log(np.maximum(self.X[idx, 0], FLOOR))
        cols = [np.ones_like(x), x, self.X[idx, 1], x * self.X[idx, 1]]
        return np.stack(cols[:nf], axis=1)

    def predict(self, theta, idx, nf):
        A = self.features(idx, nf)
        out = []
        for j, ax in enumerate(self.logaxes):
            out.append(np.clip(A @ theta[j * nf:(j + 1) * nf], ax[0], ax[-1]))
        return np.stack(out, axis=1)

    def msae(self, theta, idx, nf):
        """log MSAE at the rule's points, multilinear on the grid (vectorised over inputs)."""
        P = self.predict(theta, idx, nf)
        lo, t = [], []
        for j, ax in enumerate(self.logaxes):
            i = np.clip(np.searchsorted(ax, P[:, j]) - 1, 0, len(ax) - 2)
            lo.append(i)
            t.append((P[:, j] - ax[i]) / (ax[i + 1] - ax[i]))
        out = np.zeros(len(idx))
        for corner in itertools.product((0, 1), repeat=len(self.logaxes)):
            w = np.ones(len(idx))
            at = [idx]
            for j, c in enumerate(corner):
                w *= t[j] if c else 1 - t[j]
                at.append(lo[j] + c)
            out += w * self.G[tuple(at)]
        return out

    def loss(self, theta, idx, nf):
        # A weak ridge keeps coefficients finite where the clamp makes the loss flat.
        return float(np.mean(self.msae(theta, idx, nf) - self.best[idx]) + 1e-6 * theta @ theta)


def fit(c, idx, nf):
    best = None
    # Starts: each parameter low or high, and (with f) flat or falling steeply in f, so that a
    # switch between a CAD and an organic regime is reachable by the simplex.
    slopes = (0.0, -40.0) if nf >= 3 else (0.0,)
    per_param = [[(v, cf) for v in (ax[1], ax[-2]) for cf in slopes] for ax in c.logaxes]
    for s in itertools.product(*per_param):
        th0 = np.concatenate([[v, 0.0] + ([cf] if nf >= 3 else []) + [0.0] * (nf - 3)
                              for v, cf in s])
        r = minimize(c.loss, th0, args=(idx, nf), method="Nelder-Mead",
                     options={"maxiter": 6000, "xatol": 1e-4, "fatol": 1e-7})
        if best is None or r.fun < best.fun:
            best = r
    return best.x


def g(v):
    return math.exp(float(np.mean(v)))


def main():
    path = sys.argv[1]
    method = arg("--method", "aso")
    nf = {"x": 2, "x,f": 3, "x,f,xf": 4}[arg("--features", "x")]
    references = [tuple(r.split("=", 1)) for r in arg("--reference", many=True)]
    out = arg("--out")
    exclude = set(arg("--exclude", "").split(",")) - {""}
    c = Corpus(path, method, references, exclude)
    allidx = np.arange(len(c.keys))
    theta = fit(c, allidx, nf)
    names = ["c0", "cx", "cf", "cxf"][:nf]
    print(f"## {method}: {len(c.keys)} complete inputs on {len(set(c.mesh))} meshes "
          f"({path}{'; excluded: ' + ', '.join(sorted(exclude)) if exclude else ''})\n")
    print("grid: " + "; ".join(f"{p} {a}" for p, a in zip(c.params, c.axes)) + "\n")
    print("| parameter | " + " | ".join(names) + " | lo | hi |")
    print("|---|" + "---|" * (nf + 2))
    for j, p in enumerate(c.params):
        print(f"| {p} | " + " | ".join(f"{t:.4f}" for t in theta[j * nf:(j + 1) * nf]) +
              f" | {c.axes[j][0]:g} | {c.axes[j][-1]:g} |")
    print(f"\nIn sample: rule / best grid point {g(c.msae(theta, allidx, nf) - c.best):.3f} "
          "(geometric mean of MSAE ratios)" +
          "".join(f", {n} / best {g(v - c.best):.3f}" for n, v in c.ref.items()) + "\n")
    head = "| held-out mesh | inputs | auto / best (geo. mean) | auto / best (worst) |"
    sep = "|---|---|---|---|"
    if c.ref:
        head += " auto / better preset (geo. mean) | (worst) |" + "".join(
            f" {n} / best |" for n in c.ref)
        sep += "---|---|" + "---|" * len(c.ref)
    print("Leave-one-mesh-out (fit without the mesh, MSAE interpolated on its grid):\n")
    print(head + "\n" + sep)
    rows, allr = [], []
    for m in sorted(set(c.mesh)):
        test = allidx[c.mesh == m]
        th = fit(c, allidx[c.mesh != m], nf)
        pred = c.msae(th, test, nf)
        rb = pred - c.best[test]
        allr.append(rb)
        line = f"| {m} | {len(test)} | {g(rb):.3f} | {math.exp(rb.max()):.3f} |"
        if c.ref:
            better = np.minimum.reduce([v[test] for v in c.ref.values()])
            rp = pred - better
            line += f" {g(rp):.3f} | {math.exp(rp.max()):.3f} |" + "".join(
                f" {g(v[test] - c.best[test]):.3f} |" for v in c.ref.values())
        print(line)
        P = np.exp(c.predict(th, test, nf))
        for j, i in enumerate(test):
            k = c.keys[i]
            rows.append([m, *k[1:], c.X[i, 0], c.X[i, 1], *[f"{v:.4g}" for v in P[j]],
                         math.exp(pred[j]), math.exp(c.best[i]),
                         *[math.exp(v[i]) for v in c.ref.values()]])
    print(f"\nAll held-out inputs: auto / best {g(np.concatenate(allr)):.3f}")
    if out:
        with open(f"{out}/loo-{method}.csv", "w", newline="") as fh:
            w = csv.writer(fh)
            w.writerow(["mesh", "level", "direction", "fraction", "seed", "noise_level",
                        "feature_score", *[f"{p}_loo" for p in c.params], "msae_auto_loo_interp",
                        "msae_best_grid", *[f"msae_{n}" for n in c.ref]])
            w.writerows(rows)


if __name__ == "__main__":
    main()
