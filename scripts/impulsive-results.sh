#!/usr/bin/env bash
# docs/results/auto/impulsive: every method on impulsive noise (normal-direction Gaussian noise
# on a random fraction of the vertices, `meshdenoise noise --impulsive`), with auto, presets and
# a small grid scored on the ground truth (bench/auto_eval), then the report
# (scripts/impulsive-report.py). Usage: scripts/impulsive-results.sh [BUILD_DIR] [STAGE...]
# Stages (default all): methods auto report. methods: every fixed setting and the other methods'
# auto values (they depend on the estimate only); auto: `denoise` with no flags (ASO's trial and
# its method level). Inputs: fandisk, block, sharp_sphere (seeds 1-2) and bunny (seed 1, cut for
# time) at levels 0.5 and 1.0 on 10, 20 and 30 % of the vertices.
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
shift || true
stages=("$@")
[ ${#stages[@]} -eq 0 ] && stages=(methods auto report)
out=docs/results/auto/impulsive
data=../shared/data
mkdir -p "$out"
inputs=()
for l in 0.5 1.0; do
  for f in 0.1 0.2 0.3; do
    for m in fandisk block sharp_sphere; do for s in 1 2; do inputs+=("impulsive:$m:$l:$f:$s"); done; done
    inputs+=("impulsive:bunny:$l:$f:1")
  done
done
all=$(IFS=,; echo "${inputs[*]}")
ev() { OMP_NUM_THREADS=1 nice -n 10 "$build/bench/auto_eval" "$data" --inputs "$all" "$@"; }
for stage in "${stages[@]}"; do
  case $stage in
    methods)
      aso=(--setting preset=cad --setting preset=smooth)
      for a in 3 8 21; do for s in 0.5 1.3 3; do aso+=(--setting "alpha=$a sigma=$s"); done; done
      rhm=(--setting "" --setting auto)
      for s in 0.6 1.0; do for r in 2 3; do rhm+=(--setting "sigma-s=$s radius=$r"); done; done
      { ev --method aso "${aso[@]}"
        ev --method rhm "${rhm[@]}"
        for m in l0 bnf-local bnf-global; do ev --method $m --setting "" --setting auto; done
        ev --method tv --setting ""
      } | awk 'NR == 1 || !/^mesh,/' > "$out/methods.csv" ;;
    auto) ev --setting auto > "$out/auto.csv" ;;
    report) /usr/bin/python3 scripts/impulsive-report.py "$out" ;;
    *) echo "unknown stage $stage" >&2; exit 2 ;;
  esac
done
