#!/usr/bin/env bash
# Fig. 10 of docs/EXPERIMENTS.md: start, middle and end frames of one servo run (live image above the
# reference, inlier matches green with their error vectors, outliers red), and the run's error curves.
# Usage (from the project root, after building servo_experiments):
#   scripts/experiments/fig10-frames.sh [BUILD_DIR] [OUT_DIR] [SEED]
# Prints the frames' table; copies docs/figures/fig10_frames.png (downscaled 2x, 32 levels per channel) and fig10_error.png.
set -euo pipefail
B=${1:-build}; OUT=${2:-out/experiments/fig10}; SEED=${3:-0}
X=$B/bench/servo_experiments
[ -x "$X" ] || { echo "fig10: no $X (cmake --build $B --target servo_experiments)" >&2; exit 2; }
nice -n 10 "$X" frames --out="$OUT" --seed="$SEED" --setting=default --scale=2 --levels-step=8
mkdir -p docs/figures
cp "$OUT/frames.png" docs/figures/fig10_frames.png
cp "$OUT/error.png" docs/figures/fig10_error.png
