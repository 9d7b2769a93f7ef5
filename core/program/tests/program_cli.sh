#!/bin/sh
# sortcell program check|compile|run|emit end to end: the paper's program, a
# program emitted for the paper's rule on the bundled map, run on the simulator
# bus and dry; bad programs and unreachable rules exit 1 with diagnostics.
set -eu
SORTCELL=$1
SRC=$2
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
export XDG_STATE_HOME="$TMP/xdg-state"  # a config without state_dir keeps its state here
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
# cell.limits.accelerations reach the kinematics: slower joints, longer profiles, more rows.
sed -e "s#arm: arm/#arm: $SRC/configs/arm/#" -e "s#world: worlds/#world: $SRC/configs/worlds/#" \
    -e 's#^  safe_height: 0.30#  safe_height: 0.30\n  limits: {accelerations: [0.2, 0.2, 0.2, 0.2, 0.2, 0.2]}#' "$CFG" >"$TMP/slow.yaml"
"$SORTCELL" program check --config "$TMP/slow.yaml" "$SRC/examples/programs/pick_place.rl" >"$TMP/out" ||
  fail "slow check: $(cat "$TMP/out")"
SLOW=$(sed -n 's/.*: ok (\([0-9]*\) rows)$/\1/p' "$TMP/out")
[ "$SLOW" -gt 132 ] || fail "accelerations of cell.limits did not reach the kinematics: $(cat "$TMP/out")"
sed 's#accelerations: \[0.2, 0.2#speed: 1, accelerations: [-1, 0.2#' "$TMP/slow.yaml" >"$TMP/badlimits.yaml"
if "$SORTCELL" program check --config "$TMP/badlimits.yaml" "$SRC/examples/programs/pick_place.rl" 2>"$TMP/err"; then
  fail "bad cell.limits accepted"; fi
grep -q "badlimits.yaml:.*: error: unknown key 'speed' in cell.limits" "$TMP/err" || fail "limits key: $(cat "$TMP/err")"
grep -q "badlimits.yaml:.*: error: cell.limits.accelerations: expected a number" "$TMP/err" || fail "limits value: $(cat "$TMP/err")"

# The same emitted program on the socketcan bus against simulated CiA 402 drives.
CAN="$SRC/configs/program_cell_can.yaml"
"$SORTCELL" program check --config "$CAN" "$TMP/p.rl" >"$TMP/cancheck" || fail "check on socketcan: $(cat "$TMP/cancheck")"
ROWS=$(sed -n 's/.*: ok (\([0-9]*\) rows)$/\1/p' "$TMP/cancheck")
[ -n "$ROWS" ] || fail "row count: $(cat "$TMP/cancheck")"
"$SORTCELL" program run --config "$CAN" --state "$TMP/canstate" "$TMP/p.rl" >"$TMP/canrun" 2>"$TMP/canerr" ||
  fail "run on socketcan: $(tail -5 "$TMP/canerr")"
grep -q "ran $ROWS rows in .* s (simulated time)" "$TMP/canrun" || fail "socketcan run output: $(cat "$TMP/canrun")"

# Safe motion: a straight line down into the left basket is refused before anything moves.
printf 'CREAT P1\nSET P1 X 0.350 Y 0.600 Z 0.300\nCREAT P2\nSET P2 X 0.350 Y 0.600 Z 0.050\nINIT\nBEGIN\nMOVEP P1\nMOVEL P2\nEND\n' >"$TMP/dive.rl"
for mode in check run; do
  if "$SORTCELL" program $mode --config "$CFG" --state "$TMP/state" "$TMP/dive.rl" >"$TMP/out" 2>"$TMP/err"; then
    fail "$mode: the dive into the basket was accepted"
  else [ $? -eq 1 ] || fail "$mode: exit code"; fi
  grep -q "dive.rl:8:1: error: motion refused: row .* (line 8, MOVEL P2): the tool at .* enters the left destination" "$TMP/err" ||
    fail "$mode refusal: $(cat "$TMP/err")"
done
echo "program CLI: ok"
