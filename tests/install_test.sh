#!/usr/bin/env bash
# Installs the built project into a temporary prefix, then configures, builds and runs
# tests/consumer against it with find_package(meshdenoise).
#   install_test.sh BUILD_DIR SOURCE_DIR
set -euo pipefail
build=$1 src=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cmake --install "$build" --prefix "$work/prefix" >/dev/null
test -f "$work/prefix/include/meshdenoise/aso.h"
test -f "$work/prefix/bin/meshdenoise"
cmake -S "$src/tests/consumer" -B "$work/build" -DCMAKE_PREFIX_PATH="$work/prefix" \
  -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$work/build" -j2 >/dev/null
OMP_NUM_THREADS=1 "$work/build/consumer"
# The Python package, when built: importable from the prefix and working.
pkg=$(find "$work/prefix" -type d -name meshdenoise -path '*dist-packages*' | head -1)
if [[ -n "$pkg" ]]; then
  (cd "$work" && PYTHONPATH=$(dirname "$pkg") OMP_NUM_THREADS=1 /usr/bin/python3 -c '
import meshdenoise as md, sys
assert md.__file__.startswith(sys.argv[1]), md.__file__
m = md.shape("cube", 3)
r = md.denoise(md.add_noise(m.V, m.F, seed=1), m.F, iterations=3)
assert r.V.shape == m.V.shape and r.iterations == 3
' "$work/prefix")
fi
