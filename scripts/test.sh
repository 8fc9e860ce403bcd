#!/usr/bin/env bash
# Install, build, then run the whole test suite (unit tests, CLI tests, install test, and the
# shared-data tests when ../shared/data exists), then the Python module's pytest suite.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
build=${BUILD_DIR:-build}
# Tests run two at a time; one OpenMP thread each avoids oversubscribing the two cores.
OMP_NUM_THREADS=1 ctest --test-dir "$build" -j 2 --output-on-failure --timeout 900
# The Python module's tests, against the build tree's package (python/tests/conftest.py), with
# Debian's interpreter. Skipped only when the module was configured off on purpose.
if grep -q '^MESHDENOISE_BUILD_PYTHON:BOOL=OFF' "$build/CMakeCache.txt"; then
  echo "Python tests skipped: configured with -DMESHDENOISE_BUILD_PYTHON=OFF"
else
  OMP_NUM_THREADS=1 MESHDENOISE_BUILD_DIR="$build" /usr/bin/python3 -m pytest python/tests -q
fi
