#!/usr/bin/env bash
# Future work (c) of docs/EXPERIMENTS.md: the mission with each obstacle model (boxes, hulls, octomap)
# over the same seeds, one `vsrrt batch` each, then one Markdown table row per model: success, collisions,
# goals refused as in collision, path length, planning time, the planning stage (scene build included),
# time to converge and final error (medians over the runs that have them).
# Usage (from the project root, after building the vsrrt program):
#   scripts/experiments/future-obstacles.sh [BUILD_DIR] [OUT_DIR] [SEEDS] [JOBS]
# An OUT_DIR/MODEL/summary.json already there is reused (delete it to re-run that model).
set -euo pipefail
B=${1:-build}; OUT=${2:-out/experiments/obstacles}; SEEDS=${3:-0-99}; JOBS=${4:-1}
V=$B/apps/vsrrt/vsrrt
[ -x "$V" ] || { echo "future-obstacles: no $V (cmake --build $B --target vsrrt)" >&2; exit 2; }
command -v jq >/dev/null || { echo "future-obstacles: needs jq (scripts/install-deps.sh)" >&2; exit 2; }

median() { sort -g | awk '{v[NR]=$1} END {if (NR == 0) print "-"; else if (NR % 2) print v[(NR+1)/2]; else print (v[NR/2]+v[NR/2+1])/2}'; }

echo "| obstacles | seeds | success | collisions | goals refused (goal_in_collision) | path length median [rad] | planning median [ms] | planning stage median [ms] | time to converge median [s] | final error median [mm] |"
echo "|---|---|---|---|---|---|---|---|---|---|"
for model in boxes hulls octomap; do
  dir=$OUT/$model
  if [ ! -f "$dir/summary.json" ]; then
    nice -n 10 "$V" batch --seeds "$SEEDS" --jobs "$JOBS" --no-report --perception-obstacles "$model" --out "$dir" \
      > "$OUT/$model.log" 2>&1 || true  # a batch below its criteria still exits after writing summary.json
  fi
  S=$dir/summary.json
  [ -f "$S" ] || { echo "future-obstacles: $model wrote no $S (see $OUT/$model.log)" >&2; exit 1; }
  runs=$(jq '.per_run | length' "$S")
  success=$(jq '[.per_run[] | select(.succeeded)] | length' "$S")
  collisions=$(jq '[.per_run[].collisions // 0] | add' "$S")
  refused=0; stage_ms=(); converge=()
  for rec in "$dir"/seed_*/run.json; do
    [ -f "$rec" ] || continue
    [ "$(jq -r '.plan.status // empty' "$rec")" = goal_in_collision ] && refused=$((refused + 1))
    stage_ms+=("$(jq '.planning_stage_time_s // empty | . * 1000' "$rec")")
    converge+=("$(jq '.time_to_converge_s // empty' "$rec")")
  done
  path=$(jq -r '.per_run[].path_length_rad // empty' "$S" | median)
  plan_ms=$(jq -r '.per_run[].planning_time_s // empty | . * 1000' "$S" | median)
  final=$(jq -r '.per_run[].final_position_error_mm // empty' "$S" | median)
  stage=$(printf '%s\n' "${stage_ms[@]}" | grep -v '^$' | median)
  conv=$(printf '%s\n' "${converge[@]}" | grep -v '^$' | median)
  printf '| %s (`--seeds %s --perception-obstacles %s`) | %s | %s | %s | %s | %.3f | %.3f | %.3f | %.3f | %.3f |\n' \
    "$model" "$SEEDS" "$model" "$runs" "$success" "$collisions" "$refused" "$path" "$plan_ms" "$stage" "$conv" "$final"
done
