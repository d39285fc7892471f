#!/usr/bin/env bash
# Regenerates the golden images under tests/baselines/ from the current code
# and prints every file it wrote. Look at each one before committing it.
#
#   scripts/update-baselines.sh [BUILD_DIR] [ctest -R regex]
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
filter=${2:-}
if [ ! -d "$build" ]; then
  echo "update-baselines: no build folder '$build': run 'make build' first" >&2
  exit 2
fi
cmake --build "$build" -j "$(nproc)"
written="$build/tests/baselines-written.txt"
rm -f "$written"
args=(--output-on-failure -L gl)
[ -n "$filter" ] && args+=(-R "$filter")
# One backend is enough to write them (osmesa and egl share llvmpipe).
(cd "$build" && PBPR_UPDATE_BASELINES=1 ctest "${args[@]}" -E '_egl$') >/dev/null
if [ -s "$written" ]; then
  echo "update-baselines: wrote $(sort -u "$written" | wc -l) baseline(s):"
  sort -u "$written" | sed 's/^/  /'
  echo "Look at them (git diff --stat tests/baselines) before you commit."
else
  echo "update-baselines: no image test wrote a baseline" >&2
fi
