#!/usr/bin/env bash
# docs/results/scaling: bench_scaling's fine-noise recipe at 70K, 278K, 1.1M and 4.4M faces on
# one and two threads (its table, every phase, peak memory), and the log-log plot of seconds per
# stage (scripts/scaling-plot.py). Run on an idle machine: about 8 minutes on 2 cores, 4 GB.
# Usage: scripts/scaling-results.sh [BUILD_DIR]
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
out=docs/results/scaling
mkdir -p "$out"
tmp=$(mktemp)
trap 'rm -f "$tmp"' EXIT
{ echo "# $(date -u +%F) $(git rev-parse --short HEAD); $(lscpu | sed -n 's/^Model name: *//p'), $(nproc) cores; load before: $(cut -d' ' -f1-3 /proc/loadavg)"
  "$build/bench/bench_scaling" --data ../shared/data --max-faces 5e6 --threads 1,2 --phases
} > "$tmp"
/usr/bin/python3 scripts/scaling-plot.py "$tmp" "$out/scaling.png"
mv "$tmp" "$out/bench_scaling.txt"  # only a finished run replaces the committed one
