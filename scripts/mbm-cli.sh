#!/usr/bin/env bash
# MotionBenchMaker problems through the command line: `vsrrt plan --moveit-scene S --moveit-request R`
# on every scene*.yaml / request*.yaml pair under DIR, one process per problem (start-up, loading the
# robot and its sphere covers included in the wall time; planning_time_s from plan.json), grouped by
# scene type (the problem's folder).
# Usage: scripts/mbm-cli.sh DIR [BUILD_DIR] -- [vsrrt plan options, e.g. --urdf F --srdf F --package-path D]
# Prints a markdown table per scene type: problems, solved, median planning time [ms], median wall [s].
set -euo pipefail
DIR=${1:?usage: scripts/mbm-cli.sh DIR [BUILD_DIR] -- [plan options]}
BUILD=build
shift
if [ $# -gt 0 ] && [ "$1" != "--" ]; then BUILD=$1; shift; fi
[ $# -gt 0 ] && [ "$1" = "--" ] && shift
V=$BUILD/apps/vsrrt/vsrrt
command -v jq > /dev/null || { echo "mbm-cli: needs jq (scripts/install-deps.sh)" >&2; exit 2; }
[ -x "$V" ] || { echo "mbm-cli: no $V (build the vsrrt target)" >&2; exit 2; }
OUT=$(mktemp -d); trap 'rm -rf "$OUT"' EXIT
rows="$OUT/rows.tsv"
: > "$rows"
while IFS= read -r scene; do
  request="${scene/scene/request}"
  [ -f "$request" ] || continue
  type=$(basename "$(dirname "$scene")")
  dir="$OUT/p"
  rm -rf "$dir"
  start=$(date +%s%N)
  "$V" plan --moveit-scene "$scene" --moveit-request "$request" "$@" --out "$dir" > /dev/null 2>&1 || true
  wall=$(awk -v ns="$(( $(date +%s%N) - start ))" 'BEGIN {printf "%.3f", ns / 1e9}')
  if [ -f "$dir/plan.json" ]; then
    jq -r --arg type "$type" --arg wall "$wall" '[$type, .status, (.planning_time_s * 1000), $wall] | @tsv' "$dir/plan.json" >> "$rows"
  else
    printf '%s\tno_plan_json\t0\t%s\n' "$type" "$wall" >> "$rows"
  fi
done < <(find "$DIR" -name '*scene*.yaml' | sort)

median() { sort -n | awk '{a[NR]=$1} END {if (NR == 0) print "-"; else if (NR % 2) print a[(NR+1)/2]; else print (a[NR/2]+a[NR/2+1])/2}'; }
echo "| scene type | problems | solved | median planning [ms] | median wall per problem [s] |"
echo "| --- | ---: | ---: | ---: | ---: |"
for type in $(cut -f1 "$rows" | sort -u) all; do
  if [ "$type" = all ]; then sel=$(cat "$rows"); else sel=$(awk -F'\t' -v t="$type" '$1 == t' "$rows"); fi
  n=$(echo "$sel" | grep -c . || true)
  solved=$(echo "$sel" | awk -F'\t' '$2 == "success"' | grep -c . || true)
  plan=$(echo "$sel" | awk -F'\t' '$2 == "success" {print $3}' | median)
  wall=$(echo "$sel" | awk -F'\t' '{print $4}' | median)
  printf '| %s | %s | %s | %.1f | %.2f |\n' "$type" "$n" "$solved" "$plan" "$wall"
done
