#!/bin/sh
# bench/run.sh [--quick] [--keep]: builds what the bench needs (Release, build-bench/),
# measures recognition, scaling and sessions in one run and rewrites docs/benchmarks.md
# and docs/benchmarks/*.png. --quick: fewer scenes (under 10 minutes).
set -eu
cd "$(dirname "$0")/.."
BUILD="${SORTCELL_BENCH_BUILD:-build-bench}"
./scripts/install-deps.sh bench
if [ ! -f "$BUILD/build.ninja" ]; then
  cmake -S . -B "$BUILD" -G Ninja -DCMAKE_BUILD_TYPE=Release
fi
nice -n 10 ninja -C "$BUILD" -j2 sortcell sortcell-bench-recognition sortcell-bench-pcl-baseline \
  sortcell_plugin_global sortcell_plugin_cshot sortcell_plugin_fpfh sortcell_plugin_synthetic \
  sortcell_plugin_simulator sortcell_plugin_text sortcell_plugin_topic-tree \
  sortcell_plugin_robot-language
exec /usr/bin/python3 bench/bench.py --build "$BUILD" "$@"
