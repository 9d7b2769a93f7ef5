#!/usr/bin/env bash
# sortcell calibrate end to end: a board rendered by `sortcell synth` at a known pose gives
# back the scene's camera extrinsic (within 2 mm, 0.3 degrees over 3 frames), and frames
# without the board are refused with an error naming them.
set -euo pipefail
sortcell="$1"
tmp="$(mktemp -d "${TMPDIR:-/tmp}/sortcell-calibrate.XXXXXX")"
trap 'rm -rf "$tmp"' EXIT
cat > "$tmp/board.yaml" <<'SPEC'
objects: []
boards: [{rows: 7, cols: 10, square: 0.03, pose: {x: 0.5, y: 0.05, z: 0.0005, yaw: 35}}]
SPEC
for seed in 1 2 3; do "$sortcell" synth --world "$tmp/board.yaml" --seed "$seed" --out "$tmp/f$seed" > /dev/null; done
grep -q "T_robot_board" "$tmp/f1/boards.yaml"
"$sortcell" calibrate "$tmp"/f{1,2,3}/scene.pcd --board 7x10 --square 0.03 \
  --board-pose 0.5 0.05 0.0005 0 0 35 --out "$tmp/found.yaml" > "$tmp/out.txt"
grep -q "T_camera_board" "$tmp/out.txt"

# The 16 numbers of T_robot_camera in a camera.yaml.
matrix() { tr -d '[],' < "$1" | awk '/^T_robot_camera:/ { f = 1; sub(/^T_robot_camera:/, "") } f { for (i = 1; i <= NF; i++) print $i }' | head -n 16; }
paste <(matrix "$tmp/f1/camera.yaml") <(matrix "$tmp/found.yaml") | awk '
  { a[NR - 1] = $1; b[NR - 1] = $2 }
  END {
    if (NR != 16) { print "expected 16 numbers, found " NR; exit 1 }
    d = 0; for (i = 0; i < 3; i++) d += (a[4 * i + 3] - b[4 * i + 3]) ^ 2
    tr = 0; for (i = 0; i < 3; i++) for (j = 0; j < 3; j++) tr += a[4 * i + j] * b[4 * i + j]
    c = (tr - 1) / 2; if (c > 1) c = 1
    angle = atan2(sqrt(1 - c * c), c) * 180 / 3.14159265
    printf "camera: %.2f mm, %.3f deg\n", 1000 * sqrt(d), angle
    if (sqrt(d) > 0.002 || angle > 0.3) exit 1
  }'

# Refusals: no board in the frame, a board of another size, a bad --board.
cat > "$tmp/empty.yaml" <<'SPEC'
objects: [{name: apple, pose: {x: 0.5, y: 0}}]
SPEC
"$sortcell" synth --world "$tmp/empty.yaml" --out "$tmp/none" > /dev/null
for args in "$tmp/none/scene.pcd --board 7x10" "$tmp/f1/scene.pcd --board 8x11" "$tmp/f1/scene.pcd --board 7by10"; do
  # shellcheck disable=SC2086
  if "$sortcell" calibrate $args 2> "$tmp/err.txt"; then echo "accepted: $args"; exit 1; fi
  grep -q "error" "$tmp/err.txt"
done
grep -q "none/scene.pcd: error: no checkerboard" <("$sortcell" calibrate "$tmp/none/scene.pcd" 2>&1 || true)
echo "calibrate_cli: ok"
