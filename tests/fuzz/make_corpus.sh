#!/usr/bin/env bash
# Rebuilds the seed corpora of tests/fuzz/corpus/<target>/ from the project's
# own examples, configs and formats (small files only). Run from anywhere;
# the result is committed, so fuzzing starts from real inputs.
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
out="$root/tests/fuzz/corpus"
rm -rf "$out"
mkdir -p "$out"/{program,understanding_en,understanding_zh,semantic_map,cell_config,rule_base,pcd,can,camera}

# Robot language: the example program and one statement of each kind.
cp "$root"/examples/programs/*.rl "$out/program/"
cat >"$out/program/variables.rl" <<'RL'
CREAT I1
SET I1 3
INC I1
DEC I1
CREAT B2
SET B2 I1
ADD B2 2
SUB B2 1
CREAT P1
SET P1 X 0.5 Y 0.1 Z 0.3 YAW 30
CREAT P2
SET P2 P1
ADD P2 Z 0.1
CLEAR P2
CREAT J1
SET J1 0 20 90 0 70 0
CREAT J2
SET J2 J1
ADD J2 5 0 0 0 0 0
INIT
BEGIN
MOVEJ J1 V 40
MOVEP P1 V 30
MOVEL P1 V 0.1
TIMER I1
PAUSE
HAND ON
HAND OFF
END
RL
printf 'INIT\nBEGIN\nMOVEP X 0.5 Y 0 Z 0.3\nEND\n' >"$out/program/bad_operand.rl"

# Commands: every line of the examples' dialogues and the speech evaluation lists.
n=0
emit_lines() {  # file dir
  while IFS= read -r line; do
    [ -n "$line" ] || continue
    n=$((n + 1))
    printf '%s' "$line" >"$2/line_$n.txt"
  done <"$1"
}
for f in "$root"/examples/fruit_sorting/*_script.txt "$root"/examples/fruit_sorting/paper_dialogue.txt \
         "$root"/examples/fruit_sorting/invalid_rules.txt "$root"/configs/speech/eval_commands.txt \
         "$root"/configs/speech/eval_offdomain.txt; do
  emit_lines "$f" "$out/understanding_en"
done
emit_lines "$root/examples/fruit_sorting/paper_dialogue_zh.txt" "$out/understanding_zh"
for f in "$out"/understanding_en/*; do grep -q '[^ -~]' "$f" && mv "$f" "$out/understanding_zh/" || true; done

# Semantic maps, cell configs, cameras.
cp "$root"/examples/maps/*.xml "$out/semantic_map/"
cp "$root"/configs/*.yaml "$out/cell_config/"
cp "$root"/configs/camera/*.yaml "$out/camera/"

# Rule bases in the format rule_store.cpp writes.
cat >"$out/rule_base/two_rules.yaml" <<'YAML'
# sortcell rule base: the sorting rules users gave (topic tree: object -> destination)
version: 1
rules:
  - id: 1
    text: "Place all red apples in the left basket."
    language: en
    object: {name: apple, colour: red, size: ~, quantity: all}
    destination: {name: basket, location: left}
  - id: 2
    text: "把两个大桃子放到右边的筐里。"
    language: zh
    object: {name: peach, colour: ~, size: big, quantity: 2}
    destination: {name: ~, location: right}
YAML
printf 'version: 1\nrules: []\n' >"$out/rule_base/empty.yaml"

# Point clouds: ascii and binary PCD, ascii PLY (a few points, one NaN).
cat >"$out/pcd/ascii_xyzrgb.pcd" <<'PCD'
# .PCD v0.7 - Point Cloud Data file format
VERSION 0.7
FIELDS x y z rgb
SIZE 4 4 4 4
TYPE F F F U
COUNT 1 1 1 1
WIDTH 2
HEIGHT 2
VIEWPOINT 0 0 0 1 0 0 0
POINTS 4
DATA ascii
0.1 0.2 0.9 16711680
0.2 0.2 0.9 65280
nan nan nan 0
0.2 0.3 1.0 255
PCD
cat >"$out/pcd/ascii_xyz.ply" <<'PLY'
ply
format ascii 1.0
element vertex 3
property float x
property float y
property float z
end_header
0 0 1
0.1 0 1
0 0.1 1
PLY
/usr/bin/python3 - "$out/pcd/binary_xyzrgba.pcd" <<'PY'
import struct, sys
pts = [(0.1, 0.2, 0.9, 0xFFFF0000), (0.2, 0.1, 0.8, 0xFF00FF00), (0.0, 0.0, 1.1, 0xFF0000FF)]
head = ("# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\nFIELDS x y z rgba\n"
        "SIZE 4 4 4 4\nTYPE F F F U\nCOUNT 1 1 1 1\nWIDTH 3\nHEIGHT 1\n"
        "VIEWPOINT 0 0 0 1 0 0 0\nPOINTS 3\nDATA binary\n")
with open(sys.argv[1], "wb") as f:
    f.write(head.encode())
    for p in pts:
        f.write(struct.pack("<fffI", *p))
PY

# CAN: raw 16-byte SocketCAN frames (id, dlc, 3 pad bytes, 8 data bytes) of a
# drive's start-up and a move, and a candump -l log.
/usr/bin/python3 - "$out/can" <<'PY'
import struct, sys, os
def frame(cob, data):
    return struct.pack("<IB3x8s", cob, len(data), bytes(data).ljust(8, b"\0"))
def sdo_dl(node, index, sub, value, size):
    cmd = 0x23 | ((4 - size) << 2)
    return frame(0x600 + node, [cmd, index & 0xFF, index >> 8, sub] + list(struct.pack("<I", value)))
def sdo_ul(node, index, sub):
    return frame(0x600 + node, [0x40, index & 0xFF, index >> 8, sub, 0, 0, 0, 0])
startup = b"".join([
    frame(0x000, [0x81, 1]), frame(0x701, [0x00]), sdo_ul(1, 0x1000, 0), sdo_dl(1, 0x1017, 0, 100, 2),
    sdo_dl(1, 0x6060, 0, 1, 1), frame(0x000, [0x01, 1]), sdo_dl(1, 0x6040, 0, 0x06, 2),
    sdo_dl(1, 0x6040, 0, 0x07, 2), sdo_dl(1, 0x6040, 0, 0x0F, 2), sdo_ul(1, 0x6041, 0)])
move = b"".join([frame(0x201, list(struct.pack("<Hi", 0x1F, 4096))), frame(0x080, []),
                 frame(0x201, list(struct.pack("<Hi", 0x0F, 4096))), frame(0x080, [])])
replies = b"".join([frame(0x581, [0x43, 0x00, 0x10, 0, 0x92, 0x01, 0x02, 0x00]),
                    frame(0x581, [0x80, 0x40, 0x60, 0, 0x00, 0x00, 0x02, 0x06]),
                    frame(0x081, [0x11, 0x86, 0x08, 0, 0, 0, 0, 0]), frame(0x181, [0x37, 0x12, 0, 0, 0, 0])])
for name, data in [("startup.bin", startup), ("move.bin", move), ("replies.bin", replies),
                   ("mixed.bin", startup + move + replies)]:
    with open(os.path.join(sys.argv[1], name), "wb") as f:
        f.write(data)
with open(os.path.join(sys.argv[1], "candump.log"), "w") as f:
    f.write("(0.000) vcan0 000#8101\n(0.001) vcan0 701#00\n(0.010) vcan0 12345678#R\n")
PY
echo "corpora in $out:"
for d in "$out"/*/; do printf '  %-18s %3d files\n' "$(basename "$d")" "$(ls "$d" | wc -l)"; done
