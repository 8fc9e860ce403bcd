#!/usr/bin/env python3
"""The prototype of the noise estimate's detail step (docs/methods/estimate.md, Method, step 6;
the library's version restricts the rings to the centre's side of sharp features; md.info now
prints the corrected level, so the "library" column is corrected and the "hybrid" one applies
the correction twice: kept as the record of the study): detail finer than the fit
reads as noise, but its share grows with the size of the fitted neighbourhood while white noise
reads the same at every size. This prototype (numpy only, not the library's estimator: no crease
handling, so CAD meshes read high) fits a quadric height field to the 2-ring and to the 3-ring of
3000 sampled vertices (uniform weights, the centre left out, the offset normalised by
sqrt(1 + |a|^2) as in estimate.cpp), takes each scale's robust deviation s2, s3 (MAD) in mean edge
lengths, and extrapolates to no detail with a fixed growth of the detail variance, (3/2)^q between
the two rings: sigma^2 = max(g s2^2 - s3^2, 0) / (g - 1), g = 1.5^q, q = 3 (read off the clean meshes,
where s3^2 / s2^2 was 2.3-9.4). The prototype's own deviations read low at high noise (plain
averaged frames; an icosphere without detail reads s2 0.347 at level 0.4 and 0.547 at 0.8, while
s3^2 / s2^2 stays 0.99-1.01), so it also prints the hybrid: the library's noise_level scaled by
sqrt(max(g - r, 0) / (g - 1)), r = s3^2 / s2^2, which is 1 where r = 1. Prints a Markdown table:
library / prototype / hybrid per cell.
Usage: PYTHONPATH=build/python python3 scripts/two-scale-study.py [DATA_DIR] [MESH ...]"""
import os
import sys

import numpy as np

import meshdenoise as md

args = sys.argv[1:] if __name__ == "__main__" else []
data = args[0] if args else "../shared/data"
names = args[1:] or ["ChineseDragon-10kv.off", "gargoyle.off", "man.off", "nicolo.obj", "bunny.obj",
                     "camel.off", "lion-head.off", "bear.off", "diplodocus.off",
                     "mannequin-devil.off"]
levels = [0.0, 0.05, 0.1, 0.2, 0.4, 0.8]
Q = 3.0
G = 1.5 ** Q


def neighbours(F, n):
    e = np.concatenate([F[:, [0, 1]], F[:, [1, 2]], F[:, [2, 0]]])
    e = np.concatenate([e, e[:, ::-1]])
    e = np.unique(e, axis=0)
    start = np.searchsorted(e[:, 0], np.arange(n + 1))
    return [e[start[i]:start[i + 1], 1] for i in range(n)]


def scales(V, F, adj, sample):
    n = len(V)
    x = np.cross(V[F[:, 1]] - V[F[:, 0]], V[F[:, 2]] - V[F[:, 0]])
    N = np.zeros((n, 3))
    for c in range(3):
        np.add.at(N, F[:, c], x)
    N /= np.maximum(np.linalg.norm(N, axis=1), 1e-300)[:, None]
    for _ in range(8):  # frames from 1-ring averaged normals, as estimate.cpp
        M = N.copy()
        for i in range(n):
            M[i] += N[adj[i]].sum(0)
        N = M / np.maximum(np.linalg.norm(M, axis=1), 1e-300)[:, None]
    le = np.mean(np.linalg.norm(V[F[:, 1]] - V[F[:, 0]], axis=1))
    z = {2: [], 3: []}
    for i in sample:
        ring, seen = [i], {int(i)}
        frontier = [i]
        for k in (1, 2, 3):
            nxt = []
            for v in frontier:
                for u in adj[v]:
                    if int(u) not in seen:
                        seen.add(int(u))
                        nxt.append(u)
            ring += nxt
            frontier = nxt
            if k < 2:
                continue
            nb = np.array(ring[1:])
            if len(nb) < 12:
                continue
            nrm = N[i]
            t1 = np.cross(nrm, [1.0, 0, 0])
            if np.linalg.norm(t1) < 0.1:
                t1 = np.cross(nrm, [0, 1.0, 0])
            t1 /= np.linalg.norm(t1)
            t2 = np.cross(nrm, t1)
            d = V[nb] - V[i]
            u, v, h = d @ t1 / le, d @ t2 / le, d @ nrm
            X = np.stack([np.ones_like(u), u, v, u * u, u * v, v * v], 1)
            try:
                a = np.linalg.solve(X.T @ X, X.T)[0]
            except np.linalg.LinAlgError:
                continue
            z[k].append(-(a @ h) / np.sqrt(1 + a @ a))
    mad = lambda r: 1.4826 * np.median(np.abs(np.asarray(r) - np.median(r)))
    return mad(z[2]) / le, mad(z[3]) / le


def two_scale(V, F, adj, sample):
    """(sigma, s2, s3) in mean edge lengths: the extrapolated noise level and the two scales'."""
    s2, s3 = scales(V, F, adj, sample)
    return np.sqrt(max(G * s2 * s2 - s3 * s3, 0.0) / (G - 1)), s2, s3


def sample_of(V):
    return np.random.default_rng(0).choice(len(V), size=min(len(V), 3000), replace=False)


def main():
    print("| mesh | " + " | ".join(f"N {l}" for l in levels) + " |")
    print("|---|" + "---|" * len(levels))
    for name in names:
        c = md.read(os.path.join(data, "clean", name))
        adj, sample = neighbours(c.F, len(c.V)), sample_of(c.V)
        cells = []
        for level in levels:
            V = md.add_noise(c.V, c.F, level, seed=1) if level else c.V
            two, s2, s3 = two_scale(V, c.F, adj, sample)
            lib = md.info(V, c.F)["noise_level"]
            r = (s3 / s2) ** 2 if s2 > 0 else 1.0
            hybrid = lib * np.sqrt(max(G - r, 0.0) / (G - 1))
            cells.append(f"{lib:.3f} / {two:.3f} / {hybrid:.3f}")
        print(f"| {name.rsplit('.', 1)[0]} | " + " | ".join(cells) + " |", flush=True)


if __name__ == "__main__":
    main()
