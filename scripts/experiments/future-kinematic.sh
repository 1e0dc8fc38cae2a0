#!/usr/bin/env bash
# Future work (c) of docs/EXPERIMENTS.md: how large a kinematic error the servo still corrects. Each
# seed's drawn joint offsets and link-length changes are scaled (same directions, x0.5 ... x8 the
# default magnitude: 0.9 deg / 4 mm std per joint); default servo parameters (SURF, ratio 0.5).
# Usage (from the project root, after building servo_experiments):
#   scripts/experiments/future-kinematic.sh [BUILD_DIR] [OUT_DIR] [SEEDS]
set -euo pipefail
B=${1:-build}; OUT=${2:-out/experiments/kinematic}; SEEDS=${3:-0-9}
X=$B/bench/servo_experiments
[ -x "$X" ] || { echo "future-kinematic: no $X (cmake --build $B --target servo_experiments)" >&2; exit 2; }
settings=()
for k in 0.5 1 2 3 4 6 8; do settings+=("--setting=kinematic_x$k:kinematic_scale=$k"); done
# At the large errors, the paper's knobs: a looser ratio, and the N best matches.
settings+=("--setting=kinematic_x6_ratio_0.7:kinematic_scale=6,ratio=0.7"
           "--setting=kinematic_x8_ratio_0.7:kinematic_scale=8,ratio=0.7"
           "--setting=kinematic_x8_N50_ratio_1.0:kinematic_scale=8,ratio=1.0,max_matches=50")
nice -n 10 "$X" servo --out="$OUT" --seeds="$SEEDS" --per-seed "${settings[@]}" \
  --plot=kinematic:kinematic_x1,kinematic_x2,kinematic_x4,kinematic_x6,kinematic_x8
mkdir -p docs/figures
cp "$OUT/kinematic_mean_error_px.svg" docs/figures/future_kinematic_mean_error_px.svg
# Matching at the landing for the larger errors (why it breaks).
for k in 2 4 6 8; do
  echo; echo "Wrist matches at the landing, kinematic error x$k:"
  nice -n 10 "$X" fig8 --out="$OUT/fig8_x$k" --seeds="$SEEDS" --kinematic-scale="$k" --ratios=1,0.7,0.5
done
