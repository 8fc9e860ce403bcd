"""Notebook-style: denoise a noisy mesh, then plot the histogram of per-face normal errors
before and after (matplotlib, Agg backend: no display needed).

    PYTHONPATH=build/python /usr/bin/python3 python/examples/error_histogram.py [NOISY CLEAN] [-o OUT.png]

Without files it uses a generated CAD-like part with seeded noise.
"""
import argparse

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import meshdenoise as md  # noqa: E402

parser = argparse.ArgumentParser()
parser.add_argument("meshes", nargs="*", help="NOISY CLEAN (same connectivity)")
parser.add_argument("-o", "--output", default="error-histogram.png")
args = parser.parse_args()

# %% the meshes
if args.meshes:
    noisy, clean = md.read(args.meshes[0]), md.read(args.meshes[1])
else:
    V, F = md.shape("cad_part", 20)   # the generator behind `meshdenoise demo`
    clean = md.Mesh(V, F)
    noisy = md.Mesh(md.add_noise(V, F, level=0.3, seed=1), F)

# %% denoise and measure
result = md.denoise(noisy.V, noisy.F, method="aso", preset="cad")
before = np.degrees(md.face_normal_angles(noisy.V, noisy.F, clean.V))
after = np.degrees(md.face_normal_angles(result.V, noisy.F, clean.V))
metrics = md.evaluate(result.V, noisy.F, clean.V, clean.F)
print(f"MSAE {md.msae(noisy.V, noisy.F, clean.V):.4g} -> {metrics['msae']:.4g} rad^2, "
      f"E_v,2 {metrics['ev2_bbox']:.3g} of the bbox diagonal")

# %% the histogram
fig, ax = plt.subplots(figsize=(6, 3.5))
bins = np.linspace(0, max(before.max(), after.max()), 60)
ax.hist(before, bins=bins, alpha=0.6, label="noisy")
ax.hist(after, bins=bins, alpha=0.6, label=f"ASO ({result.iterations} iterations)")
ax.set_xlabel("face normal error (degrees)")
ax.set_ylabel("faces")
ax.set_yscale("log")
ax.legend()
fig.tight_layout()
fig.savefig(args.output, dpi=120)
print(f"wrote {args.output}")
