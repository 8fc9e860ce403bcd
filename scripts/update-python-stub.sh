#!/usr/bin/env bash
# Rewrites python/meshdenoise/__init__.pyi from the library's parameter tables (the built module's
# meshdenoise._stubgen). python/tests/test_stubs.py fails when the committed stub differs.
set -euo pipefail
cd "$(dirname "$0")/.."
build=${BUILD_DIR:-build}
PYTHONPATH="$build/python" /usr/bin/python3 -m meshdenoise._stubgen --output python/meshdenoise/__init__.pyi
