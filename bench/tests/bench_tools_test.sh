#!/bin/sh
# sortcell-bench-recognition's osd-truth, score and recognise modes on a real OSD scene.
# $1: the executable, $2: the shared data folder, $3: a cell config (the milk scene's).
set -eu
exe="$1"
scene="$2/osd_mosd/test31.pcd"
if [ ! -f "$scene" ]; then
  echo "skipped: $scene not found"
  exit 0
fi
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
"$exe" osd-truth --out "$tmp/s" "$scene" | grep -q ": 3 labelled objects"
ln -s "$scene" "$tmp/s/scene.pcd"
# A map with one object on the first truth centroid and one far away.
first=$(grep -o 'x="[^"]*" y="[^"]*" z="[^"]*"' "$tmp/s/truth.xml" | head -1)
cat > "$tmp/map.xml" <<XML
<?xml version="1.0"?>
<semantic_map frame="robot" stamp="0">
  <object id="1" category="unknown" name="unknown" $first qx="0" qy="0" qz="0" qw="1"/>
  <object id="2" category="unknown" name="unknown" x="5" y="5" z="5" qx="0" qy="0" qz="0" qw="1"/>
</semantic_map>
XML
printf '%s\t%s\t1.5\t2.5\n' "$tmp/s" "$tmp/map.xml" > "$tmp/list.tsv"
"$exe" score --segmentation --pipeline p --set OSD --out "$tmp/r.jsonl" --input "$tmp/list.tsv"
grep -q '"accurate":1' "$tmp/r.jsonl"
grep -q '"missed":2' "$tmp/r.jsonl"
grep -q '"false":1' "$tmp/r.jsonl"
# A malformed list names its line.
printf 'only-one-field\n' > "$tmp/bad.tsv"
if "$exe" score --pipeline p --set OSD --out "$tmp/r2.jsonl" --input "$tmp/bad.tsv" 2> "$tmp/err"; then
  echo "a malformed list was accepted"
  exit 1
fi
grep -q "bad.tsv:1:1: expected" "$tmp/err"
# The warm-up pass is untimed: one line per scene, from the timed pass alone.
"$exe" recognise --warm-up --segmentation --config "$3" --pipeline p --set OSD \
  --out "$tmp/w.jsonl" "$tmp/s" "$tmp/s" 2> /dev/null
[ "$(wc -l < "$tmp/w.jsonl")" -eq 2 ]
[ "$(grep -c '"warm_up":true' "$tmp/w.jsonl")" -eq 2 ]
echo ok
