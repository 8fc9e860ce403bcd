#!/usr/bin/env bash
# The other methods' part of the auto preset's corpus (bench/auto_corpus): the one or two
# parameters each auto rule sets, over a grid, on 6 small clean meshes or patches at 4 noise settings.
# Usage: scripts/fit-auto-methods.sh [BUILD_DIR] [OUT_DIR] [fit]: `fit` skips the corpus runs.
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
out=${2:-docs/results/auto/corpus}
data=../shared/data
mkdir -p "$out"
common=(--meshes cube,part@5000,anchor_dense@5000,lion-head@5000,camel@5000,gen-icosphere
        --levels 0.1,0.3,0.6 --random-levels 0.45 --impulsive none)
run() { OMP_NUM_THREADS=1 nice -n 15 "$build/bench/auto_corpus" "$data" "${common[@]}" "$@"; }
if [ "${3:-}" != fit ]; then {
  run --method l0 --grid lambda=0.05,0.1,0.2,0.4,0.8,1.6
  run --method bnf-local --grid sigma-s=0.2,0.3,0.45,0.65,0.9 --grid iterations=5,10,20 | tail -n +2
  run --method bnf-global --grid lambda=0.003,0.01,0.03 --grid sigma-s=0.2,0.35,0.5,0.7 | tail -n +2
} > "$out/corpus-methods.csv"; fi
# rhm and tv have no rule yet (their corpus runs, sigma-s 0.2-0.7 and alpha 1-16, were cut for
# time: about 10 s per RHM run on the shared machine); they keep their defaults under auto.
for m in l0 bnf-local bnf-global; do
  /usr/bin/python3 scripts/fit-auto.py "$out/corpus-methods.csv" --method $m --out "$out"
done | tee "$out/methods-fit.md"
