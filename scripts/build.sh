#!/usr/bin/env bash
# Configures and builds sortcell into build/ (or $SORTCELL_BUILD_DIR).
# Usage: scripts/build.sh [extra cmake args...]
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${SORTCELL_BUILD_DIR:-$root/build}"
"$root/scripts/install-deps.sh"
jobs="${SORTCELL_JOBS:-$(nproc)}"
if [ ! -f "$build/build.ninja" ]; then
  cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release "$@"
elif [ $# -gt 0 ]; then
  cmake "$build" "$@"
fi
cmake --build "$build" -j "$jobs"
