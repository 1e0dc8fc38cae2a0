#!/usr/bin/env bash
# Fig. 7 of docs/EXPERIMENTS.md: RRT vs RRT* on the tabletop reach problems of planning_bench (left arm,
# neutral start, 3-6 random objects, seeds 0..N-1), path length and planning time, and their ratios.
# Usage (from the project root, after building planning_bench; needs jq and awk):
#   scripts/experiments/fig7-rrt-vs-rrtstar.sh [BUILD_DIR] [OUT_DIR] [SEEDS] [TIME_BUDGET_S]
set -euo pipefail
B=${1:-build}; OUT=${2:-out/experiments/fig7}; N=${3:-100}; T=${4:-1.0}
P=$B/bench/planning_bench
[ -x "$P" ] || { echo "fig7: no $P (cmake --build $B --target planning_bench)" >&2; exit 2; }
mkdir -p "$OUT"
nice -n 10 "$P" --reach --seeds="$N" --time="$T" --planners=RRT,RRTstar --backends=spheres --out="$OUT" \
  > "$OUT/planning_bench.txt" 2> /dev/null
cat "$OUT/planning_bench.txt" >&2
J=$OUT/tabletop_reach.json
echo "| planner | solved | time median / mean / p90 [ms] | joint path, unsimplified, median [rad] | joint path, simplified, median [rad] | hand path, median [m] |"
echo "| --- | --- | --- | --- | --- | --- |"
for p in RRT RRTstar; do
  jq -r --arg k "$p/spheres" --arg p "$p" '.[$k] | "| \($p) | \(.solved_fraction * 100 | round)% | \(.median_time_ms * 100 | round / 100) / \(.mean_time_ms * 100 | round / 100) / \(.p90_time_ms * 100 | round / 100) | \(.median_raw_length_rad * 1000 | round / 1000) | \(.median_simplified_length_rad * 1000 | round / 1000) | \(.median_ee_length_m * 1000 | round / 1000) |"' "$J"
done
# Per problem (paired): RRT* / RRT ratios of the unsimplified joint path length and of the time, from the
# OMPL log (properties in the order planning_bench writes them: 10 = solution length, 14 = time).
awk -F'; ' '
  /^geometric_/ { planner = $0; run = 0; next }
  /^[0-9]+ runs$/ { inruns = 1; next }
  /^\.$/ { inruns = 0; next }
  inruns && NF >= 15 { run++; len[planner, run] = $11; t[planner, run] = $15; solved[planner, run] = $13; n = run }
  END {
    for (i = 1; i <= n; i++)
      if (solved["geometric_RRT", i] == 1 && solved["geometric_RRTstar", i] == 1)
        print len["geometric_RRTstar", i] / len["geometric_RRT", i], t["geometric_RRTstar", i] / t["geometric_RRT", i]
  }' "$OUT/tabletop_reach.log" > "$OUT/paired_ratios.txt"
# 10th percentile, median, 90th percentile of column $1 of the paired ratios.
quantiles() {
  cut -d' ' -f"$1" "$OUT/paired_ratios.txt" | sort -g | awk -v fmt="$2" '{ v[NR] = $1 } END {
    m = NR; med = (v[int((m + 1) / 2)] + v[int(m / 2) + 1]) / 2
    printf("| " fmt " | " fmt " | " fmt " |", v[int(0.1 * m) + 1], med, v[int(0.9 * m)]) }'
}
echo
echo "| paired ratio RRT* / RRT ($(wc -l < "$OUT/paired_ratios.txt") problems) | 10th pct | median | 90th pct |"
echo "| --- | --- | --- | --- |"
echo "| unsimplified joint path length $(quantiles 1 %.3f)"
echo "| planning time $(quantiles 2 %.0f)"
grep -E "shorter|time ratio" "$OUT/planning_bench.txt" || true
