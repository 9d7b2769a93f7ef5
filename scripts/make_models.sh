#!/usr/bin/env bash
# Rebuilds the bundled fruit model library configs/models/fruit the way the paper builds
# its models offline: for each fruit, Kinect-like views rendered around it beside a
# checkerboard (sortcell synth --model-views), each view's camera pose found from the board
# in that view (sortcell calibrate --views), then sortcell model build. The library is
# replaced only when every model was built. Run after changing the assets; commit the result.
# usage: scripts/make_models.sh [BUILD_DIR]
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${1:-${SORTCELL_BUILD_DIR:-$root/build}}"
if [ ! -f "$build/build.ninja" ] && [ ! -f "$build/Makefile" ]; then
  cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release
fi
cmake --build "$build" --target sortcell -- -j2
sortcell="$build/bin/sortcell"
work="$(mktemp -d "${TMPDIR:-/tmp}/sortcell-models.XXXXXX")"
trap 'rm -rf "$work"' EXIT
mkdir -p "$work/library"

# One model: views, their poses from the board, the model; the output goes to $work/<id>.log.
build_one() {
  local id="$1"
  shift
  "$sortcell" synth --model-views "$id" --views 8 --seed 1 "$@" --out "$work/$id" \
    > "$work/$id.log" 2>&1 &&
    "$sortcell" calibrate --views "$work/$id/build.yaml" --board 7x10 --square 0.025 \
      --out "$work/$id/posed.yaml" >> "$work/$id.log" 2>&1 &&
    "$sortcell" model build "$work/$id/posed.yaml" --out "$work/library/$id" \
      >> "$work/$id.log" 2>&1 &&
    touch "$work/$id.ok"
}

# Model id and its build flags: the fruit the paper sorts in two sizes get size classes;
# banana and pear have a direction worth estimating, the others turn freely about z.
# Models are independent, so JOBS of them (default 2) are built at once.
jobs="${JOBS:-2}"
ids=()
while read -r id flags; do
  [ -z "$id" ] && continue
  ids+=("$id")
  while [ "$(jobs -rp | wc -l)" -ge "$jobs" ]; do wait -n || true; done
  # shellcheck disable=SC2086  # flags are words
  build_one "$id" $flags &
done <<'LIST'
011_banana --asymmetric
012_strawberry
013_apple --size-classes
013_apple_green --size-classes
014_lemon
015_peach
016_pear --asymmetric
017_orange
018_plum
carambola --size-classes
granny_apple --size-classes
LIST
wait
failed=0
for id in "${ids[@]}"; do
  if [ -f "$work/$id.ok" ]; then
    tail -n 1 "$work/$id.log"
  else
    echo "make_models.sh: $id failed:" >&2
    cat "$work/$id.log" >&2
    failed=1
  fi
done
if [ "$failed" -ne 0 ]; then
  echo "make_models.sh: configs/models/fruit left as it was" >&2
  exit 1
fi

rm -rf "$root/configs/models/fruit"
mv "$work/library" "$root/configs/models/fruit"
echo "configs/models/fruit: $(ls "$root/configs/models/fruit" | wc -l) models"
