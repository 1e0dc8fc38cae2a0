#!/usr/bin/env bash
# Fig. 9 of docs/EXPERIMENTS.md: servo error against iterations for Lowe ratios 1.0, 0.7, 0.5, 0.3, the
# paper's normalization (sum of squared pixel errors / matches used), and its proposed fix, a fixed
# number N of best matches; with and without the outlier rule (X84) the servo adds to the paper.
# Usage (from the project root, after building servo_experiments):
#   scripts/experiments/fig9-ratio-servo.sh [BUILD_DIR] [OUT_DIR] [SEEDS]
# Prints the markdown table; copies the figures to docs/figures/fig9_*.svg.
set -euo pipefail
B=${1:-build}; OUT=${2:-out/experiments/fig9}; SEEDS=${3:-0-19}
X=$B/bench/servo_experiments
[ -x "$X" ] || { echo "fig9: no $X (cmake --build $B --target servo_experiments)" >&2; exit 2; }
nice -n 10 "$X" servo --out="$OUT" --seeds="$SEEDS" \
  --setting=ratio_1.0:ratio=1.0 --setting=ratio_0.7:ratio=0.7 --setting=ratio_0.5:ratio=0.5 \
  --setting=ratio_0.3:ratio=0.3 \
  --setting=N50_ratio_1.0:ratio=1.0,max_matches=50 --setting=N50_ratio_0.7:ratio=0.7,max_matches=50 \
  --setting=N20_ratio_1.0:ratio=1.0,max_matches=20 \
  --setting=ratio_1.0_no_X84:ratio=1.0,reject_outliers=0 --setting=ratio_0.7_no_X84:ratio=0.7,reject_outliers=0 \
  --setting=ratio_0.5_no_X84:ratio=0.5,reject_outliers=0 \
  --setting=N50_ratio_1.0_no_X84:ratio=1.0,max_matches=50,reject_outliers=0 \
  --setting=N50_ratio_0.7_no_X84:ratio=0.7,max_matches=50,reject_outliers=0 \
  --plot=ratio:ratio_1.0,ratio_0.7,ratio_0.5,ratio_0.3 \
  --plot=fixed_n:ratio_1.0,ratio_0.7,N50_ratio_1.0,N50_ratio_0.7,N20_ratio_1.0 \
  --plot=no_x84:ratio_1.0_no_X84,ratio_0.7_no_X84,ratio_0.5_no_X84,N50_ratio_1.0_no_X84,N50_ratio_0.7_no_X84
mkdir -p docs/figures
for p in ratio fixed_n no_x84; do
  for m in normalized_error mean_error_px; do
    [ -f "$OUT/${p}_$m.svg" ] && cp "$OUT/${p}_$m.svg" "docs/figures/fig9_${p}_$m.svg"
  done
done
for s in ratio_1.0 ratio_0.7 ratio_0.5 ratio_0.3 N50_ratio_1.0 ratio_1.0_no_X84; do
  [ -f "$OUT/$s/normalized_error.svg" ] && cp "$OUT/$s/normalized_error.svg" "docs/figures/fig9_seeds_$s.svg"
done
exit 0
