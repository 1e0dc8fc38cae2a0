#!/usr/bin/env bash
# The Fig. 6 table of docs/EXPERIMENTS.md: `vsrrt segment` on the seeded simulated scenes, with the
# arms in the initial (neutral) pose and with the left arm over the table, against issue 3's targets.
# Usage: scripts/segment-seeds.sh [BUILD_DIR] [FIRST_SEED] [LAST_SEED]   (default: build 0 49; needs jq)
#        SCENE=FILE.yaml draws the seeded scenes on another base scene; ARMS="initial" or "over_table"
#        runs one arm pose only; CONFIG=FILE.yaml passes segmentation parameters (--config).
# Prints a markdown table (one row per seed and arm pose) and a summary; exit 1 when a target is missed.
set -euo pipefail
V=${1:-build}/apps/vsrrt/vsrrt
FIRST=${2:-0}
LAST=${3:-49}
command -v jq > /dev/null || { echo "segment-seeds: needs jq (scripts/install-deps.sh)" >&2; exit 2; }
[ -x "$V" ] || { echo "segment-seeds: no $V (build the vsrrt target)" >&2; exit 2; }
ARMS=${ARMS:-initial over_table}
scene_flag=()
[ -n "${SCENE:-}" ] && scene_flag=(--scene "$SCENE")
[ -n "${CONFIG:-}" ] && scene_flag+=(--config "$CONFIG")
OUT=$(mktemp -d); trap 'rm -rf "$OUT"' EXIT

echo "| seed | arm | matched / visible (hidden) | mean IoU | min IoU | points covered | arm points left (of) | normal [deg] | height [mm] | boxes on robot | time [ms] |"
echo "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |"
for seed in $(seq "$FIRST" "$LAST"); do
  for arm in $ARMS; do
    flag=""
    [ "$arm" = over_table ] && flag="--arm-over-table"
    dir="$OUT/$seed-$arm"
    # shellcheck disable=SC2086
    "$V" segment "${scene_flag[@]}" --seed "$seed" $flag --out "$dir" > /dev/null || true
    [ -f "$dir/metrics.json" ] || { echo "segment-seeds: seed $seed ($arm) wrote no metrics.json" >&2; exit 1; }
    jq -r --arg seed "$seed" --arg arm "$arm" '
      def r(n): if . == null then "-" else (. * pow(10; n) | round) / pow(10; n) end;
      ([.per_object[] | select(.visible) | .best_iou] | min) as $min_iou |
      "| \($seed) | \($arm) | \(.objects_matched) / \(.objects_total) (\(.objects_hidden)) | \(.mean_iou | r(3)) | \($min_iou | r(3)) | \(.object_points_covered | r(4)) | \(.arm_points_left // 0 | r(4)) (\(.arm_points_reached)) | \(.table_normal_error_deg | r(3)) | \(.table_height_error_mm | r(2)) | \(.obstacles_on_robot) | \(.time_ms.total | r(1)) |"' \
      "$dir/metrics.json"
  done
done

# Summary per arm pose against the targets of issue 3.
echo
echo "| arm | runs | every object matched | mean IoU (min / mean) | points covered (min) | arm points left (max; runs with the arm in reach) | normal [deg] (max) | height [mm] (max) | runs with a box on the robot | hidden objects | time [ms] (median) |"
echo "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |"
fail=0
for arm in $ARMS; do
  line=$(jq -s -r --arg arm "$arm" '
    def r(n): (. * pow(10; n) | round) / pow(10; n);
    def median: sort | .[(length / 2 | floor)];
    (map(select(.objects_matched == .objects_total)) | length) as $all |
    "| \($arm) | \(length) | \($all) / \(length) | \(map(.mean_iou) | min | r(3)) / \(map(.mean_iou) | add / length | r(3)) | \(map(.object_points_covered) | min | r(4)) | \(map(.arm_points_left // 0) | max | r(4)) (\(map(select(.arm_points_reached >= 100)) | length)) | \(map(.table_normal_error_deg) | max | r(3)) | \(map(.table_height_error_mm) | max | r(2)) | \(map(select(.obstacles_on_robot > 0)) | length) | \(map(.objects_hidden) | add) | \(map(.time_ms.total) | median | r(1)) |"' \
    "$OUT"/*-"$arm"/metrics.json)
  echo "$line"
  ok=$(jq -s '
    all(.[]; .objects_matched == .objects_total and .mean_iou >= 0.8 and .object_points_covered >= 0.999 and
             (.arm_points_left // 0) <= 0.005 and .table_normal_error_deg <= 1 and .table_height_error_mm <= 5 and
             .obstacles_on_robot == 0)' "$OUT"/*-"$arm"/metrics.json)
  [ "$ok" = true ] || fail=1
done
echo
echo "Targets (issue 3): every visible object matched (IoU >= 0.5), mean IoU >= 0.8, points covered >= 0.999,"
echo "arm points left <= 0.005, table normal <= 1 deg, height <= 5 mm, no obstacle box on the robot."
if [ "$fail" -eq 0 ]; then echo "All runs meet every target."; else echo "Some runs miss a target (see the rows)."; fi
exit "$fail"
