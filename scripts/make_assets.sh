#!/usr/bin/env bash
# Makes the bundled reduced copy of the YCB fruit in configs/assets/ycb/ from the full
# scans (default ../shared/data/ycb_fruit): meshes decimated to ~1500 triangles (VTK quadric
# decimation), vertex colours baked from the texture, textures box-filtered to 512 px.
# usage: scripts/make_assets.sh [SRC_DIR] [BUILD_DIR]
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
src="${1:-$root/../shared/data/ycb_fruit}"
build="${2:-$root/build}"
out="$root/configs/assets/ycb"

if [ ! -d "$src" ]; then
  echo "make_assets: error: no YCB fruit folder at $src" >&2
  exit 1
fi
if [ ! -f "$build/build.ninja" ] && [ ! -f "$build/Makefile" ]; then
  cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release
fi
cmake --build "$build" --target sortcell_make_assets -- -j2
tool="$(find "$build" -name sortcell_make_assets -type f -perm -u+x | head -n1)"

mkdir -p "$out"
"$tool" "$src" "$out" 1500 512
du -sh "$out"
