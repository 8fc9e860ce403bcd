#!/usr/bin/env python3
"""Monte-Carlo SURE of whole-mesh results against their true errors (the prototype behind
SelectCriterion::Sure, docs/methods/auto.md "SURE").

For each input and candidate: MSAE (rad^2), the true squared position error per vertex and its
normal-direction part (in units of s^2, s = the estimated noise level x the clean mesh's mean
edge length), and SURE = (|y - f(y)|^2 - #V s^2 + 2 s^2 b.(f(y + eps b) - f(y)) / eps) / (#V s^2),
eps = 0.3 s, b = +-1 per vertex (seed 7) along the vertex normals of the noisy input
(sure_noisy) or of preset smooth's result (sure_pilot; sure_pilot_proj also projects the fit
term onto those normals). Writes docs/results/auto/sure/prototype.csv.
usage: sure-study.py [--build DIR] [--data DIR] [--out FILE] INPUTS  (pair:NAME or MESH:LEVEL)
"""
import csv, sys
import numpy as np

import study_inputs

args, md = study_inputs.parse('docs/results/auto/sure/prototype.csv',
                              lambda ap: ap.add_argument('inputs'))

out = csv.writer(open(args.out, 'w', newline=''))
out.writerow(['input', 'candidate', 'msae', 'pos_mse', 'nrm_mse', 'sure_noisy', 'sure_pilot', 'sure_pilot_proj'])
for spec in args.inputs.split(','):
    name, noisy, clean = study_inputs.load(md, args.data, spec)
    V, F = noisy.V, noisy.F
    nv = len(V)
    level = md.info(noisy)['noise_level']
    s = level * md.info(clean)['mean_edge_length']  # the estimate's clean edge length, stand-in
    signs = np.random.default_rng(7).choice([-1.0, 1.0], size=nv)[:, None]
    candidates = [('cad', dict(method='aso', preset='cad')), ('smooth', dict(method='aso', preset='smooth')),
                  ('quadratic-strong', dict(method='aso', preset='smooth', norm='quadratic', alpha=0.5, sigma=1.0)),
                  ('quadratic', dict(method='aso', preset='smooth', norm='quadratic', alpha=1.0, sigma=1.0)),
                  ('rhm', dict(method='rhm', sigma_s=float(np.clip(1.75 * level, 0.35, 1)), radius=2))]
    res = {k: md.denoise(V, F, **kw).V for k, kw in candidates}
    pilot = study_inputs.vnormals(res['smooth'], F)
    b_noisy, b_pilot = signs * study_inputs.vnormals(V, F), signs * pilot
    cn = study_inputs.vnormals(clean.V, F)
    eps = 0.3 * s
    for k, kw in candidates:
        f0 = res[k]
        d_noisy = np.sum(b_noisy * (md.denoise(V + eps * b_noisy, F, **kw).V - f0)) / eps / nv
        d_pilot = np.sum(b_pilot * (md.denoise(V + eps * b_pilot, F, **kw).V - f0)) / eps / nv
        fit = np.sum((V - f0) ** 2) / nv / s ** 2
        fit_proj = np.sum(np.sum(pilot * (V - f0), 1) ** 2) / nv / s ** 2
        out.writerow([name, k, md.msae(f0, F, clean.V), np.sum((f0 - clean.V) ** 2) / nv / s ** 2,
                      np.sum(np.sum(cn * (f0 - clean.V), 1) ** 2) / nv / s ** 2,
                      fit - 1 + 2 * d_noisy, fit - 1 + 2 * d_pilot, fit_proj - 1 + 2 * d_pilot])
    print(name, file=sys.stderr, flush=True)
