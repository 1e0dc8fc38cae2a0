#!/usr/bin/env bash
# The Fig. 8 table of docs/EXPERIMENTS.md: matches kept / precision per detector and Lowe ratio on the
# Oxford graffiti pairs. Usage: scripts/graf-table.sh [BUILD_DIR] [DATA_DIR]   (needs jq)
set -euo pipefail
V=${1:-build}/apps/vsrrt/vsrrt
G=${2:-../shared/data}/oxford-graf
[ -d "$G" ] || { echo "graf-table: no data at $G" >&2; exit 2; }
OUT=$(mktemp -d); trap 'rm -rf "$OUT"' EXIT
echo "| detector | pair | 1.0 | 0.8 | 0.7 | 0.5 | 0.3 |"; echo "| --- | --- | --- | --- | --- | --- | --- |"
# surf: the defaults (the 400x320 images are upsampled 2x, SurfParams::upsample_below_px); surf
# --surf-upsample-below 0: the same SURF on the images as they are; then the tuned row and OpenCV's.
for det in "surf" "surf --surf-upsample-below 0" "surf --surf-upsample --surf-threshold 50 --surf-octaves 2" sift orb akaze brisk; do
  for k in 2 3; do
    row="| ${det//--surf-/} | graf1 -> graf$k |"
    for r in 1.0 0.8 0.7 0.5 0.3; do
      rm -rf "$OUT/run"
      # shellcheck disable=SC2086
      $V match --img1 "$G/graf1.png" --img2 "$G/graf$k.png" --homography "$G/H_graf1_to_graf$k.txt" \
        --detector $det --ratio "$r" --out "$OUT/run" > /dev/null || true
      [ -f "$OUT/run/matches.json" ] || { echo "run failed: $det $k $r" >&2; exit 1; }
      row="$row $(jq -r '"\(.counts.kept) / \(if .counts.kept > 0 then (.precision * 1000 | round / 1000) else "-" end)"' "$OUT/run/matches.json") |"
    done
    echo "$row"
  done
done
