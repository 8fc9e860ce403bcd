#!/usr/bin/env bash
# docs/results/auto: the auto preset on held-out inputs (bench/auto_eval), then the report
# (scripts/auto-report.py). Usage: scripts/auto-results.sh [BUILD_DIR] [STAGE...]
# Stages (default all): presets tuned rule auto spread methods sheets report; margin (not in the
# default list: the spread stage with the RHM margin on, SelectOptions::rhm_margin) and margin-auto
# (the auto stage with it, then scripts/margin-report.py). Each but sheets and report
# writes OUT/STAGE.csv; sheets renders error maps (meshdenoise render) of the two inputs where auto
# and the better preset differ most in each direction (gargoyle at 0.4 and bunny at 0.7, seed 1).
# Inputs: the five shared pairs, and the six meshes of Table 1 at noise 0.2 / 0.4 / 0.7 (normal
# direction), seeds 1-3 on fandisk and block, seed 1 on the four large ones (cut for time).
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
shift || true
stages=("$@")
[ ${#stages[@]} -eq 0 ] && stages=(presets tuned rule auto spread methods sheets report)
out=docs/results/auto
data=../shared/data
mkdir -p "$out"
pairs=pair:fandisk-0.3,pair:block-0.4,pair:sharp_sphere-0.3,pair:nicolo-0.2,pair:bunny-0.2
small=() large=()
for l in 0.2 0.4 0.7; do
  for s in 1 2 3; do small+=("noise:fandisk:$l:$s" "noise:block:$l:$s"); done
  for m in casting joint bunny gargoyle; do large+=("noise:$m:$l:1"); done
done
all="$pairs,$(IFS=,; echo "${small[*]}"),$(IFS=,; echo "${large[*]}")"
tuned_inputs="pair:fandisk-0.3,pair:block-0.4,pair:sharp_sphere-0.3,pair:nicolo-0.2,noise:fandisk:0.2:1,noise:fandisk:0.4:1,noise:fandisk:0.7:1,noise:block:0.2:1,noise:block:0.4:1,noise:block:0.7:1"
spread_inputs="$pairs,noise:fandisk:0.2:1,noise:fandisk:0.4:1,noise:fandisk:0.7:1,noise:block:0.2:1,noise:block:0.4:1,noise:block:0.7:1,noise:joint:0.7:1,noise:casting:0.7:1"
ev() { OMP_NUM_THREADS=1 nice -n 10 "$build/bench/auto_eval" "$data" "$@"; }
for stage in "${stages[@]}"; do
  case $stage in
    presets) ev --inputs "$all" --setting preset=cad --setting preset=smooth > "$out/presets.csv" ;;
    tuned)
      grid=()
      for a in 3 5 8 13 21; do for s in 0.5 0.8 1.3 3; do
        grid+=(--setting "alpha=$a sigma=$s" --setting "alpha=$a sigma=$s unfold=both")
      done; done
      ev --inputs "$tuned_inputs" "${grid[@]}" > "$out/tuned.csv" ;;
    rule) ev --inputs "$all" --setting rule > "$out/rule.csv" ;;
    auto) ev --inputs "$all" --setting auto > "$out/auto.csv" ;;
    spread)  # the auto choice and its 8 neighbours: ASO's alpha, sigma, RHM's radius, sigma-s or bnf-global's lambda, sigma-s x 0.8 / 1.25
      nb=(--setting auto)
      for fa in 0.8 1 1.25; do for fs in 0.8 1 1.25; do
        [ "$fa" = 1 ] && [ "$fs" = 1 ] && continue
        nb+=(--setting "auto alpha?*=$fa radius?*=$fa lambda?*=$fa sigma?*=$fs sigma-s?*=$fs")
      done; done
      ev --inputs "$spread_inputs" "${nb[@]}" > "$out/spread.csv" ;;
    margin)  # the same with SelectOptions::rhm_margin 1.25 (off by default): auto and its neighbours
      nb=(--setting auto)
      for fa in 0.8 1 1.25; do for fs in 0.8 1 1.25; do
        [ "$fa" = 1 ] && [ "$fs" = 1 ] && continue
        nb+=(--setting "auto alpha?*=$fa radius?*=$fa lambda?*=$fa sigma?*=$fs sigma-s?*=$fs")
      done; done
      mkdir -p "$out/margin"
      ev --inputs "$spread_inputs" --select select-criterion=renoise --select select-rhm-margin=1.25 "${nb[@]}" > "$out/margin/spread-margin.csv" ;;
    margin-auto)
      mkdir -p "$out/margin"
      ev --inputs "$all" --select select-criterion=renoise --select select-rhm-margin=1.25 --setting auto > "$out/margin/auto-margin.csv"
      /usr/bin/python3 scripts/margin-report.py "$out" ;;
    methods)
      { for m in l0 bnf-local bnf-global rhm tv; do
          ev --inputs "pair:fandisk-0.3,pair:block-0.4,pair:sharp_sphere-0.3,pair:nicolo-0.2,noise:fandisk:0.2:1,noise:fandisk:0.7:1" \
             --method $m --setting "" --setting auto
        done; } | awk 'NR == 1 || !/^mesh,/' > "$out/methods.csv" ;;
    sheets)
      cli="$build/meshdenoise"
      tmp=$(mktemp -d)
      mkdir -p "$out/sheets"
      rm -f "$out/sheets/"*.png
      for case in gargoyle:0.2:smooth gargoyle:0.4:smooth bunny:0.7:cad; do
        IFS=: read -r mesh level preset <<< "$case"
        name=$mesh-$level
        clean=$(ls "$data/clean/$mesh".* | head -n 1)
        "$cli" noise "$clean" -o "$tmp/$name.obj" --level "$level" --seed 1 --quiet
        for p in auto "$preset"; do
          OMP_NUM_THREADS=1 nice -n 10 "$cli" denoise "$tmp/$name.obj" -o "$tmp/$name-$p.obj" --preset "$p" --quiet
          "$cli" render "$tmp/$name-$p.obj" -o "$out/sheets/$name-$p.png" \
            --error-against "$clean" --size 500x500 --quiet
        done
      done
      rm -r "$tmp" ;;
    report) /usr/bin/python3 scripts/auto-report.py "$out" ;;
    *) echo "unknown stage $stage" >&2; exit 2 ;;
  esac
done
