#!/usr/bin/env bash
# Future work (b) of docs/EXPERIMENTS.md: the depth in the interaction matrix. The paper uses one rough
# constant Z* = 0.3 m for every point at the desired features; here also the reference's depth image
# (the goal geometry), other constants, and L at the current features or the mean of the two.
# Usage (from the project root, after building servo_experiments):
#   scripts/experiments/future-depth.sh [BUILD_DIR] [OUT_DIR] [SEEDS]
set -euo pipefail
B=${1:-build}; OUT=${2:-out/experiments/depth}; SEEDS=${3:-0-19}
X=$B/bench/servo_experiments
[ -x "$X" ] || { echo "future-depth: no $X (cmake --build $B --target servo_experiments)" >&2; exit 2; }
nice -n 10 "$X" servo --out="$OUT" --seeds="$SEEDS" \
  --setting=constant_0.3m_desired:depth_source=constant \
  --setting=constant_0.15m_desired:depth_source=constant,desired_depth=0.15 \
  --setting=constant_0.4m_desired:depth_source=constant,desired_depth=0.4 \
  --setting=constant_0.6m_desired:depth_source=constant,desired_depth=0.6 \
  --setting=constant_1.0m_desired:depth_source=constant,desired_depth=1.0 \
  --setting=reference_depth_desired:depth_source=reference_depth \
  --setting=constant_0.3m_current:interaction=current \
  --setting=reference_depth_current:depth_source=reference_depth,interaction=current \
  --setting=reference_depth_mean:depth_source=reference_depth,interaction=mean \
  --setting=reference_depth_desired_gain_3:depth_source=reference_depth,gain=3 \
  --plot=depth:constant_0.15m_desired,constant_0.3m_desired,constant_0.4m_desired,constant_0.6m_desired,constant_1.0m_desired,reference_depth_desired
mkdir -p docs/figures
cp "$OUT/depth_mean_error_px.svg" docs/figures/future_depth_mean_error_px.svg
