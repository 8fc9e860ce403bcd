#!/usr/bin/env bash
# Lists every place where the library converts a read-only view (VerticesRef / FacesRef,
# include/meshdenoise/mesh.h) into an owning matrix, i.e. copies a caller's array. It compiles
# src/*.cpp (syntax only) with an Eigen plugin that deletes Matrix(const Ref<const Matrix>&), so
# each such conversion is a compile error, and fails if one is not a known, intended working copy
# (KNOWN below). Run it after changing function signatures or merging: a `const Vertices&`
# parameter that receives a view copies it silently. Slow (one compiler run per source file), so
# not part of ctest.
set -euo pipefail
cd "$(dirname "$0")/.."
# The methods' own working arrays, not copies of the input: "file: source line". (The
# selection's copy is of a mesh no larger than its patches together, 6000 faces by default.)
KNOWN=(
  "src/denoise.cpp: Faces F = mesh.F;"
  "src/estimate.cpp: Faces Fo = F;"
  "src/noise.cpp: Vertices out = V;"
  "src/rhm.cpp: Vertices V = V0, faired(V0.rows(), 3);"
  "src/select_options.cpp: return {TriMesh{Vertices(V), Faces(F)}};"
  "src/vertex_update.cpp: Vertices X = V0;"
  "src/vertex_update.cpp: Vertices X = V0, next = V0;"
)
plugin=$(mktemp --suffix=.h)
trap 'rm -f "$plugin"' EXIT
cat > "$plugin" <<'PLUGIN'
template <typename S_>
Matrix(const Eigen::Ref<const Matrix, 0, S_>&, int = 0) = delete;
PLUGIN
status=0
for f in src/*.cpp; do
  while IFS=: read -r file line _; do
    text=$(sed -n "${line}p" "$file" | sed 's/^ *//')
    entry="$file: $text"
    if printf '%s\n' "${KNOWN[@]}" | grep -qxF "$entry"; then
      echo "intended  $file:$line  $text"
    else
      echo "COPY      $file:$line  $text"
      status=1
    fi
  done < <(g++ -fsyntax-only -std=c++20 -fopenmp -frounding-math -DCGAL_USE_GMPXX=1 \
             "-DEIGEN_MATRIX_PLUGIN=\"$plugin\"" -Iinclude -I/usr/include/suitesparse \
             -isystem /usr/include/eigen3 "$f" 2>&1 |
           grep -E "^$f:[0-9]+:[0-9]+: error: use of deleted function" | sort -u || true)
done
exit $status
