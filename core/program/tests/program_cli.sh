#!/bin/sh
# sortcell program check|compile|run|emit end to end: the paper's program, a
# program emitted for the paper's rule on the bundled map, run on the simulator
# bus and dry; bad programs and unreachable rules exit 1 with diagnostics.
set -eu
SORTCELL=$1
SRC=$2
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
CFG="$SRC/configs/program_cell.yaml"
fail() { echo "FAILED: $*" >&2; exit 1; }

"$SORTCELL" program check --config "$CFG" "$SRC/examples/programs/pick_place.rl" >"$TMP/out"
grep -q "pick_place.rl: ok (132 rows)" "$TMP/out" || fail "check of pick_place.rl: $(cat "$TMP/out")"
"$SORTCELL" program compile --config "$CFG" "$SRC/examples/programs/pick_place.rl" >"$TMP/table"
[ "$(grep -c ' 4 MOV ' "$TMP/table")" -gt 100 ] || fail "compile table"

"$SORTCELL" program emit --config "$CFG" --map "$SRC/examples/maps/paper_scene.xml" --out "$TMP/p.rl"
grep -q "red apple (object 3) -> left basket" "$TMP/p.rl" || fail "emit: $(cat "$TMP/p.rl")"
! grep -q "green" "$TMP/p.rl" || fail "green apples are not the rule's"
"$SORTCELL" program check --config "$CFG" "$TMP/p.rl" >/dev/null || fail "emitted program does not check"
"$SORTCELL" program run --config "$CFG" --state "$TMP/state" "$TMP/p.rl" >"$TMP/run" || fail "run: $(cat "$TMP/run")"
grep -q "ran .* rows" "$TMP/run" || fail "run output"
"$SORTCELL" program run --config "$CFG" --dry-run "$TMP/p.rl" >"$TMP/dry" || fail "dry run"
grep -q "dry run: gripper close" "$TMP/dry" || fail "dry run log: $(head "$TMP/dry")"

printf 'INIT\nBEGIN\nMOVX P1\nHAND\n' >"$TMP/bad.rl"
if "$SORTCELL" program check --config "$CFG" "$TMP/bad.rl" 2>"$TMP/err"; then fail "bad program accepted"; else [ $? -eq 1 ] || fail "exit code"; fi
grep -q "bad.rl:3:1: error: unknown command 'MOVX'" "$TMP/err" || fail "diagnostic: $(cat "$TMP/err")"
grep -q "bad.rl:4:5: error: HAND expects ON or OFF" "$TMP/err" || fail "second diagnostic"

sed 's/x="0.350" y="0.650" z="0.060"/x="1.600" y="0.600" z="0.100"/' "$SRC/examples/maps/paper_scene.xml" >"$TMP/far.xml"
if "$SORTCELL" program emit --config "$CFG" --map "$TMP/far.xml" 2>"$TMP/err"; then fail "unreachable basket accepted"; fi
grep -q "the left basket at (1.60, 0.60, 0.10) is out of reach" "$TMP/err" || fail "unreachable: $(cat "$TMP/err")"
echo "program CLI: ok"
