#!/usr/bin/env bash
# Generates the auto preset's training corpus (bench/auto_corpus) and fits the ASO rule
# (scripts/fit-auto.py). Usage: scripts/fit-auto.sh [BUILD_DIR] [OUT_DIR] [fit]
# Two shards at nice 10, one OpenMP thread each; about 20 minutes of wall time on 2 busy cores.
# The coefficients it prints go into src/choose_options.cpp (kAsoRule) by hand, with this
# command in the comment; OUT_DIR keeps corpus-aso.csv, the fit log and loo.csv.
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
out=${2:-docs/results/auto/corpus}
data=../shared/data
mkdir -p "$out"
# What was cut to fit the budget: 3000-face patches (NAME@3000) of 11 of the shared clean meshes
# plus the small cube and three generated shapes; none of the meshes of Table 1 or of the
# published pairs (they are the held-out evaluation); 8 noise settings, one seed each (seeds
# differ per setting); a 6 x 4 grid plus the two presets; penalty, K and the vertex stage stay at preset cad's values.
common=(--grid alpha=3,5,8,13,21,34 --grid sigma=0.5,0.8,1.3,3
        --point "alpha=4 sigma=0.7"
        --point "alpha=8 sigma=3 penalty=0.8"
        --levels 0.05,0.15,0.3,0.5,0.8 --random-levels 0.3,0.7 --impulsive 0.4:0.2)
if [ "${3:-}" != fit ]; then  # `fit` as third argument: refit the stored corpus only
OMP_NUM_THREADS=1 nice -n 10 "$build/bench/auto_corpus" "$data" \
  --meshes camel@3000,bear@3000,part@3000,blade@3000,cheese@3000,cube,gen-cube,gen-icosphere "${common[@]}" > "$out/corpus-aso-1.csv" &
OMP_NUM_THREADS=1 nice -n 10 "$build/bench/auto_corpus" "$data" \
  --meshes lion-head@3000,ChineseDragon-10kv@3000,man@3000,anchor_dense@3000,mech-holes-shark@3000,gen-cad_part "${common[@]}" > "$out/corpus-aso-2.csv" &
wait
{ cat "$out/corpus-aso-1.csv"; tail -n +2 "$out/corpus-aso-2.csv"; } > "$out/corpus-aso.csv"
rm "$out/corpus-aso-1.csv" "$out/corpus-aso-2.csv"
fi
# blade and cheese are run but left out of the fit: their patches come out above 0.4 rad^2 for
# every setting even at noise 0.05 (the patch, not the noise, decides), and estimate 0.4 at 0.8.
/usr/bin/python3 scripts/fit-auto.py "$out/corpus-aso.csv" --method aso --features x,f \
  --exclude blade@3000,cheese@3000 \
  --reference "cad=alpha=4 sigma=0.7" --reference "smooth=alpha=8 sigma=3 penalty=0.8" \
  --out "$out" | tee "$out/fit.md"
