#!/usr/bin/env bash
# docs/results/studies/stopping: ASO's stall rule (stall-window) against the paper's stopping
# rule on 65 inputs none of which chose it: the five shared pairs, the six meshes of Table 1 at
# noise 0.2 / 0.4 / 0.7 (seeds 1-3 on fandisk and block, 1 on the others) and ten more shared
# clean meshes at the same levels (seed 1), normal direction. Presets cad and smooth, and the
# quadratic norm as auto runs it; each with the options given after the preset.
# Usage: scripts/stopping-study.sh [BUILD_DIR]   (about 20 minutes on one core)
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
out=docs/results/studies/stopping
mkdir -p "$out"
inputs=pair:fandisk-0.3,pair:block-0.4,pair:sharp_sphere-0.3,pair:nicolo-0.2,pair:bunny-0.2
for l in 0.2 0.4 0.7; do
  for s in 1 2 3; do inputs+=",noise:fandisk:$l:$s,noise:block:$l:$s"; done
  for m in casting joint bunny gargoyle bear blade camel cheese diplodocus lion-head man \
           mannequin-devil mech-holes-shark part; do inputs+=",noise:$m:$l:1"; done
done
ev() { OMP_NUM_THREADS=1 nice -n 10 "$build/bench/auto_eval" ../shared/data --inputs "$inputs" "$@"; }
settings=()
for p in "preset=cad" "preset=smooth" "preset=smooth norm=quadratic sigma=1 alpha=1" \
         "preset=smooth norm=quadratic sigma=1 alpha=0.5"; do
  for w in 0 10 15; do settings+=(--setting "$p stall-window=$w"); done
done
ev "${settings[@]}" > "$out/results.csv"
python3 scripts/stopping-report.py "$out/results.csv" > "$out/README.md"
