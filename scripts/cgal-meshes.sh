#!/usr/bin/env bash
# Held-out meshes from Debian's libcgal-demo (CGAL's data/meshes, LGPL-3.0 / GPL-3.0+ as Debian
# ships them), for evaluations on shapes that are neither in ../shared/data nor in the auto
# corpus. Nothing is committed: the package is downloaded (apt-get download, no install) and the
# meshes land in DEST/clean, with DEST/pairs linked to ../shared/data/pairs and DEST/clean also
# holding links to ../shared/data/clean, so that bench/auto_eval DEST reads either set.
# Usage: scripts/cgal-meshes.sh DEST
set -euo pipefail
cd "$(dirname "$0")/.."
dest=${1:?usage: scripts/cgal-meshes.sh DEST}
shared=$(cd ../shared/data 2>/dev/null && pwd) || { echo "cgal-meshes.sh: ../shared/data not found" >&2; exit 2; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
chmod 777 "$tmp"  # apt-get download runs as _apt where it can
(cd "$tmp" && apt-get download libcgal-demo >/dev/null)
dpkg-deb -x "$tmp"/libcgal-demo_*.deb "$tmp/x"
mkdir -p "$tmp/data" "$dest/clean"
tar xzf "$tmp/x/usr/share/doc/libcgal-dev/data.tar.gz" -C "$tmp/data"
# Meshes of 100 KB and more that ../shared does not already hold (same file name); kitten.off
# declares no faces, blobby-shuffled.off is blobby.off renumbered, bunny00 and fandisk are the
# shared ones under other names.
find "$tmp/data" -name '*.off' -size +100k | while read -r f; do
  b=$(basename "$f" .off)
  case $b in kitten|blobby-shuffled|bunny00|fandisk) continue ;; esac
  [ -e "$shared/clean/$b.off" ] && continue
  cp "$f" "$dest/clean/$b.off"
done
for f in "$shared"/clean/*; do ln -sf "$f" "$dest/clean/"; done
ln -sfn "$shared/pairs" "$dest/pairs"
ls "$dest/clean" | sed 's/\.[a-z]*$//' | tr '\n' ' '
echo
