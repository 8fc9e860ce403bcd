#!/usr/bin/env python3
"""Plots bench_scaling's table: seconds per stage against faces, log-log, one panel per thread count.

Usage: scaling-plot.py TABLE.txt OUT.png
TABLE.txt is bench_scaling's standard output (the markdown rows; --phases lines are skipped).
"""
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

# bench_scaling's columns plotted, with their legend names.
STAGES = [("solve", "N-step CG"), ("assembly", "N-step assembly"), ("shrinkage", "P-step + weights"),
          ("operator", "operator set-up"), ("topology", "reorder + topology"),
          ("vertex factor", "vertex factorisation"), ("vertex iterations", "vertex iterations"),
          ("total s", "total")]


def read_table(path):
    header, rows = None, []
    for line in open(path):
        if not line.startswith("|"):
            continue
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if cells[0] == "faces":
            header = cells
        elif header and cells[0].replace(",", "").isdigit():
            rows.append(dict(zip(header, cells)))
    if not rows:
        sys.exit(f"{path}: no bench_scaling rows")
    return rows


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    rows = read_table(sys.argv[1])
    threads = sorted({int(r["threads"]) for r in rows})
    fig, axes = plt.subplots(1, len(threads), figsize=(6 * len(threads), 4.8), squeeze=False)
    for ax, t in zip(axes[0], threads):
        sel = sorted((r for r in rows if int(r["threads"]) == t), key=lambda r: int(r["faces"]))
        faces = [int(r["faces"]) for r in sel]
        for key, name in STAGES:
            ys = [float(r[key]) for r in sel]
            if max(ys) <= 0:
                continue
            ax.loglog(faces, [max(y, 1e-3) for y in ys], marker="o",
                      linewidth=2.5 if key == "total s" else 1.2, label=name)
        # Linear scaling through the smallest case's total, for reference.
        t0 = float(sel[0]["total s"])
        ax.loglog(faces, [t0 * f / faces[0] for f in faces], "k:", linewidth=1, label="linear in faces")
        ax.set_title(f"ASO preset smooth, {t} thread{'s' if t > 1 else ''}")
        ax.set_xlabel("faces")
        ax.set_ylabel("seconds (wall)")
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(sys.argv[2], dpi=110)


if __name__ == "__main__":
    main()
