#!/usr/bin/env bash
# The main job: installs what is missing, builds, and runs the fruit-sorting
# session on the simulator with the bundled scene (three red and two green
# apples, baskets left and right), starting fresh every time.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${SORTCELL_BUILD_DIR:-$root/build}"
"$root/scripts/build.sh"
state="$(mktemp -d "${TMPDIR:-/tmp}/sortcell-demo.XXXXXX")"
trap 'rm -rf "$state"' EXIT
"$build/bin/sortcell" run --config "$root/configs/fruit_cell.yaml" \
  --script "$root/examples/fruit_sorting/paper_dialogue.txt" --fresh --state "$state" "$@"
