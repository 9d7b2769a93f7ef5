#!/usr/bin/env bash
# Every test: installs what is missing, builds, runs the CTest suite, builds the
# out-of-tree plugin example against the installed package and runs its
# contract test, then the AddressSanitizer + UndefinedBehaviorSanitizer build
# (a subset, listed below; see docs/build.md).
# Usage: scripts/test.sh [--no-sanitize]
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${SORTCELL_BUILD_DIR:-$root/build}"
jobs="${SORTCELL_JOBS:-$(nproc)}"
sanitize=1
[ "${1:-}" = "--no-sanitize" ] && sanitize=0

step() { printf '\n== %s (%s)\n' "$1" "$(date +%H:%M:%S)"; }

step "build"
"$root/scripts/build.sh"

step "test suite"
ctest --test-dir "$build" --output-on-failure -j "$jobs"

step "out-of-tree plugin example"
"$root/examples/third_party_plugin/check.sh" "$build"

# Under the sanitizers: the parts whose tests have been run clean under ASan +
# UBSan so far (see docs/build.md); the rest join as they are checked.
asan_tests=(understanding_tests topic_tree_tests topic_tree_contract test_canopen
  simulator.contract socketcan.contract)
asan_ctest='^(understanding_tests|topic_tree_tests|topic_tree_contract|canopen.unit|simulator.contract|socketcan.contract)$'
if [ "$sanitize" = 1 ]; then
  step "AddressSanitizer + UndefinedBehaviorSanitizer build (subset)"
  asan="${build}-asan"
  [ -f "$asan/build.ninja" ] || cmake -S "$root" -B "$asan" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DSORTCELL_SANITIZE=address
  cmake --build "$asan" -j "$jobs" --target "${asan_tests[@]}"
  ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
    ctest --test-dir "$asan" --output-on-failure -j "$jobs" -R "$asan_ctest"
fi
step "all tests passed"
