#!/usr/bin/env bash
# Builds every libFuzzer target of tests/fuzz with clang-14 (ASan + UBSan +
# libFuzzer) in build-fuzz/ and runs each for SECONDS (default 60), then prints
# the executions per target. Exit 1 when a target found something: its input is
# in build-fuzz/findings/<target>/ (copy it to tests/fuzz/regressions/<target>/
# once fixed, so CI replays it).
#
#   tools/fuzz.sh [SECONDS] [TARGET...]
#
# Environment: FUZZ_BUILD (folder, default build-fuzz), FUZZ_JOBS (ninja -j, default 2).
set -euo pipefail

root=$(cd "$(dirname "$0")/.." && pwd)
seconds=${1:-60}
shift || true
build=${FUZZ_BUILD:-$root/build-fuzz}
jobs=${FUZZ_JOBS:-2}

# clang-14 and libFuzzer (Debian packages: the `fuzz` group of scripts/install-deps.sh).
have_fuzzer() { compgen -G "/usr/lib/llvm-14/lib/clang/*/lib/linux/libclang_rt.fuzzer-x86_64.a" >/dev/null; }
if ! command -v clang++-14 >/dev/null || ! have_fuzzer; then
  if [ "$(id -u)" -eq 0 ]; then
    "$root/scripts/install-deps.sh" fuzz
  fi
  if ! command -v clang++-14 >/dev/null || ! have_fuzzer; then
    echo "fuzz.sh: clang-14 is missing; run: sudo apt-get install -y clang-14 libfuzzer-14-dev" >&2
    exit 1
  fi
fi

if [ ! -f "$build/build.ninja" ]; then
  cmake -S "$root" -B "$build" -G Ninja \
    -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DCMAKE_C_COMPILER=clang-14 -DCMAKE_CXX_COMPILER=clang++-14 \
    -DCMAKE_C_FLAGS=-fsanitize=fuzzer-no-link -DCMAKE_CXX_FLAGS=-fsanitize=fuzzer-no-link \
    -DSORTCELL_SANITIZE=address -DSORTCELL_FUZZ=ON -DSORTCELL_BUILD_TESTS=OFF >/dev/null
fi

# target:max_len (bytes): room for a real input of its kind, small enough to mutate well.
all_targets=(program:8192 understanding_en:512 understanding_zh:512 semantic_map:8192
             cell_config:4096 rule_base:4096 pcd:16384 can:1024 camera:2048)
selected=("$@")
targets=()
for entry in "${all_targets[@]}"; do
  name=${entry%%:*}
  if [ ${#selected[@]} -eq 0 ] || printf '%s\n' "${selected[@]}" | grep -qx "$name"; then
    targets+=("$entry")
  fi
done
[ ${#targets[@]} -gt 0 ] || { echo "fuzz.sh: no such target: ${selected[*]}" >&2; exit 1; }

names=()
for entry in "${targets[@]}"; do names+=("fuzz_${entry%%:*}"); done
nice -n 10 ninja -C "$build" -j"$jobs" "${names[@]}"

export ASAN_OPTIONS=${ASAN_OPTIONS:-abort_on_error=1:detect_leaks=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
results=()
status=0
for entry in "${targets[@]}"; do
  name=${entry%%:*}
  max_len=${entry##*:}
  work="$build/corpus/$name"
  findings="$build/findings/$name"
  log="$build/logs/$name.log"
  mkdir -p "$work" "$findings" "$(dirname "$log")"
  echo "== fuzz_$name: $seconds s, max_len $max_len"
  set +e
  nice -n 10 "$build/bin/fuzz_$name" "$work" "$root/tests/fuzz/corpus/$name" \
    -max_total_time="$seconds" -max_len="$max_len" -timeout=10 -rss_limit_mb=2048 \
    -artifact_prefix="$findings/" -print_final_stats=1 >"$log" 2>&1
  rc=$?
  set -e
  execs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' | tail -1)
  if [ $rc -eq 0 ]; then
    results+=("$(printf '%-18s %12s executions  no finding' "$name" "${execs:-?}")")
  else
    status=1
    artifact=$(grep -o 'Test unit written to .*' "$log" | tail -1 | sed 's/Test unit written to //')
    results+=("$(printf '%-18s %12s executions  FINDING (exit %d): %s' "$name" "${execs:-?}" "$rc" "${artifact:-see $log}")")
    grep -m3 -E 'ERROR: |SUMMARY: |fuzz invariant broken' "$log" || true
  fi
done
echo
echo "== results ($seconds s each; logs in $build/logs)"
printf '%s\n' "${results[@]}"
exit $status
