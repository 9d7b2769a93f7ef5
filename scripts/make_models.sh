#!/usr/bin/env bash
# Rebuilds the bundled fruit model library configs/models/fruit from the
# bundled meshes (configs/assets). Run after changing the assets; commit the result.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${SORTCELL_BUILD_DIR:-$root/build}"
cmake --build "$build" --target sortcell_make_fruit_models
rm -rf "$root/configs/models/fruit"
"$build/bin/sortcell_make_fruit_models" "$root/configs/models/fruit"
