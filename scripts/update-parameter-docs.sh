#!/usr/bin/env bash
# Rewrites the parameter tables in docs/methods/*.md from the library's parameter tables
# (`meshdenoise methods METHOD --markdown`). tests/test_cli.cpp fails when they differ.
set -euo pipefail
cd "$(dirname "$0")/.."
cli=${1:-build/meshdenoise}
for page in README.md docs/methods/*.md; do
  grep -q '^<!-- parameters: ' "$page" || continue
  method=$(sed -n 's/^<!-- parameters: \([a-z0-9-]*\) .*/\1/p' "$page")
  table=$("$cli" methods "$method" --markdown | sed '1,2d')
  TABLE="$table" python3 - "$page" <<'PY'
import os, re, sys
path = sys.argv[1]
text = open(path).read()
new = re.sub(r'(<!-- parameters: [^\n]*-->\n).*?(<!-- end parameters -->)',
             lambda m: m.group(1) + os.environ['TABLE'].strip('\n') + '\n' + m.group(2),
             text, flags=re.S)
open(path, 'w').write(new)
PY
done
