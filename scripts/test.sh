#!/usr/bin/env bash
# Every test: installs what is missing, builds, runs the CTest suite, builds the
# out-of-tree plugin example against the installed package and runs its
# contract test, then the AddressSanitizer + UndefinedBehaviorSanitizer and
# ThreadSanitizer builds (subsets, listed below; see docs/build.md).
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

# Under the sanitizers: every part but the cshot and fpfh plugins' own tests (the
# local-feature library is built, as the global recogniser's fallback, and runs in
# global_contract) and the calibration and model-building tools; the session runs
# closed loop with the default cell's plugins (see docs/build.md).
asan_tests=(understanding_tests topic_tree_tests topic_tree_contract test_canopen simulator.contract
  socketcan.contract test_kernel test_program test_kinematics test_robot_language
  test_robot_language_contract test_text_contract perception_tests global_contract
  global_nearest_grid_test global_icp_test global_worker_pool_test synthetic.contract pcd.contract test_session sortcell_plugin_global sortcell_plugin_synthetic
  sortcell_plugin_text sortcell_plugin_topic-tree sortcell_plugin_robot-language
  sortcell_plugin_simulator)
asan_ctest='^(understanding_tests|topic_tree_tests|topic_tree_contract|canopen.unit|simulator.contract|socketcan.contract|kernel|program.unit|kinematics.arm|robot_language.unit|test_robot_language_contract|test_text_contract|perception_tests|global_contract|global_nearest_grid_test|global_icp_test|global_worker_pool_test|synthetic.contract|pcd.contract|session)$'
# Under ThreadSanitizer: the parts that run threads of their own (the socketcan bus,
# the speech capture thread, the global recogniser's thread pool).
tsan_tests=(test_canopen socketcan.contract test_speech_parts global_contract global_worker_pool_test
  sortcell_plugin_global)
tsan_ctest='^(canopen.unit|socketcan.contract|speech_parts|global_contract|global_worker_pool_test)$'
sanitized() {  # NAME SANITIZER CTEST-REGEX TARGET...
  local dir="${build}-$1" sanitizer="$2" regex="$3"
  shift 3
  [ -f "$dir/build.ninja" ] || cmake -S "$root" -B "$dir" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DSORTCELL_SANITIZE="$sanitizer"
  cmake --build "$dir" -j "$jobs" --target "$@"
  ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:alloc_dealloc_mismatch=0 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
    TSAN_OPTIONS="halt_on_error=1 suppressions=$root/tests/tsan.supp" ctest --test-dir "$dir" --output-on-failure -j "$jobs" -R "$regex"
}
if [ "$sanitize" = 1 ]; then
  step "AddressSanitizer + UndefinedBehaviorSanitizer build (subset)"
  sanitized asan address "$asan_ctest" "${asan_tests[@]}"
  step "ThreadSanitizer build (threaded parts)"
  sanitized tsan thread "$tsan_ctest" "${tsan_tests[@]}"
fi
step "all tests passed"
