#!/usr/bin/env bash
# Fig. 8 of docs/EXPERIMENTS.md on simulated wrist images: Lowe ratio vs matches and correct matches,
# the live image at the open-loop landing against the reference taken at the goal (SURF at the paper's
# settings, the servo's gripper mask). Correct = the true camera motion (MuJoCo poses, rendered depth)
# maps the match within 3 px; "wrong" = more than 10 px off.
# Usage (from the project root, after building servo_experiments):
#   scripts/experiments/fig8-wrist-ratio.sh [BUILD_DIR] [OUT_DIR] [SEEDS] [KINEMATIC_SCALE]
# Prints the markdown table; copies the figures to docs/figures/fig8_wrist_*.svg (scale 1 only).
set -euo pipefail
B=${1:-build}; OUT=${2:-out/experiments/fig8}; SEEDS=${3:-0-19}; K=${4:-1}
X=$B/bench/servo_experiments
[ -x "$X" ] || { echo "fig8: no $X (cmake --build $B --target servo_experiments)" >&2; exit 2; }
nice -n 10 "$X" fig8 --out="$OUT" --seeds="$SEEDS" --kinematic-scale="$K"
if [ "$K" = 1 ]; then
  mkdir -p docs/figures
  cp "$OUT/fig8_precision.svg" docs/figures/fig8_wrist_precision.svg
  cp "$OUT/fig8_matches.svg" docs/figures/fig8_wrist_matches.svg
fi
