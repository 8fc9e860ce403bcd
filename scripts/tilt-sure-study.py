#!/usr/bin/env python3
"""Would a normal-aware loss judge the method level better than SURE of the positions? (A study;
docs/methods/auto.md, "Also tried and dropped".) Whole meshes, the method level's kinds of
contender (ASO cad / smooth, the quadratic norm at alpha 1 / 0.5, RHM at the rule's sigma-s and
at 1, bnf-global with ASO's vertex stage at lambda clamp(0.007 / level, 0.003, 0.7)).

Per input and contender: MSAE (rad^2) and three losses, each with its Monte-Carlo SURE and its
true value (against the clean mesh), in units of the input's own expected loss:
- pos: |f(y) - x|^2 (what auto uses);
- tilt: e^T W e, e = the normal component of the error (along preset smooth's vertex normals for
  SURE, the clean ones for the truth), W the graph Laplacian of the edges (each counted once per
  face): the first-order tilt of the faces, as if every face were equilateral;
- tilt3: the same W on each coordinate of the 3D error (no projection).
SURE of e^T W e for noise of standard deviation s along the normals: |W^1/2 (y - f)|^2 - s^2 tr W
+ 2 s^2 b^T W (f(y + eps b) - f(y)) / eps, b = +-1 per vertex (seed 7) along the pilot's normals,
eps = 0.3 s. Writes one CSV line per input and contender.
usage: tilt-sure-study.py [--build DIR] [--data DIR] [--out FILE] INPUTS  (pair:NAME or MESH:LEVEL)
"""
import csv, sys
import numpy as np

import study_inputs

args, md = study_inputs.parse('docs/results/auto/sure/tilt.csv',
                              lambda ap: ap.add_argument('inputs'))


def laplacian(F, nv):
    """x -> W x and tr W for W = sum over faces and their edges (i, j) of (x_i - x_j)^2."""
    i = np.concatenate([F[:, 0], F[:, 1], F[:, 2]])
    j = np.concatenate([F[:, 1], F[:, 2], F[:, 0]])
    degree = np.bincount(i, minlength=nv) + np.bincount(j, minlength=nv)

    def apply(x):
        y = degree * x
        np.subtract.at(y, i, x[j])
        np.subtract.at(y, j, x[i])
        return y
    return apply, float(degree.sum())


out = csv.writer(open(args.out, 'w', newline=''))
losses = ['pos', 'tilt', 'tilt3']
out.writerow(['input', 'candidate', 'msae'] + [f'{k}_{w}' for k in losses for w in ('sure', 'true')])
for spec in args.inputs.split(','):
    name, noisy, clean = study_inputs.load(md, args.data, spec)
    V, F = np.asarray(noisy.V, float), np.asarray(noisy.F, np.int32)
    Vc = np.asarray(clean.V, float)
    nv = len(V)
    info = md.info(noisy)
    level = info['noise_level']
    s = level * info['clean_mean_edge_length']  # as auto's trial: the estimate's clean edge length
    lam = float(np.clip(0.007 / level, 0.003, 0.7))
    candidates = [
        ('cad', dict(method='aso', preset='cad')), ('smooth', dict(method='aso', preset='smooth')),
        ('quadratic', dict(method='aso', preset='smooth', norm='quadratic', alpha=1.0, sigma=1.0)),
        ('quadratic-strong', dict(method='aso', preset='smooth', norm='quadratic', alpha=0.5, sigma=1.0)),
        ('rhm', dict(method='rhm', sigma_s=float(np.clip(1.75 * level, 0.35, 1)), radius=2)),
        ('rhm-strong', dict(method='rhm', sigma_s=1.0, radius=2)),
        ('bnf-global', dict(method='bnf-global', lambda_=lam, sigma_s=1.0, vertex_update='zhang',
                            vertex_iterations=30))]
    res = {k: np.asarray(md.denoise(V, F, **kw).V) for k, kw in candidates}
    u, un = study_inputs.vnormals(res['smooth'], F), study_inputs.vnormals(Vc, F)
    signs = np.random.default_rng(7).choice([-1.0, 1.0], size=nv)
    B = signs[:, None] * u
    eps = 0.3 * s
    W, trW = laplacian(F, nv)
    Wc = lambda X: np.column_stack([W(X[:, c]) for c in range(3)])
    for k, kw in candidates:
        f0 = res[k]
        d = np.asarray(md.denoise(V + eps * B, F, **kw).V) - f0
        r, e = V - f0, f0 - Vc
        row = [name, k, md.msae(f0, F, Vc)]
        row += [(np.sum(r ** 2) - nv * s * s + 2 * s * s * np.sum(B * d) / eps) / (nv * s * s),
                np.sum(e ** 2) / (nv * s * s)]
        rn, dn, en = (r * u).sum(1), (d * u).sum(1), (e * un).sum(1)
        row += [(rn @ W(rn) - s * s * trW + 2 * s * s * (signs @ W(dn)) / eps) / (s * s * trW),
                en @ W(en) / (s * s * trW)]
        row += [(np.sum(r * Wc(r)) - s * s * trW + 2 * s * s * np.sum(B * Wc(d)) / eps) / (s * s * trW),
                np.sum(e * Wc(e)) / (s * s * trW)]
        out.writerow(row)
    print(name, file=sys.stderr, flush=True)
