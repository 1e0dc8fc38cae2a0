#!/usr/bin/env bash
# Measures issue 11's three bad inputs through the program: exit code, wall and CPU time, peak memory
# (GNU time's maximum resident set) and the message, for docs/RELIABILITY.md. The inputs are the
# regression cases in fuzz/findings (replayed by `make test` too). Each is run RUNS times (default 5);
# the table gives the median wall time and the largest memory.
# Usage: scripts/reliability/bad-inputs.sh [BUILD_DIR] (default build)
set -euo pipefail
src=$(cd "$(dirname "$0")/../.." && pwd)
build=${1:-$src/build}
vsrrt="$build/apps/vsrrt/vsrrt"
runs=${RUNS:-5}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
printf 'group_name: left_arm\ngoal_constraints:\n  - joint_constraints:\n      - {joint_name: left_s0, position: 0.1}\n' \
  > "$work/request.yaml"

echo "| input | exit | wall [s] (median of $runs) | CPU [s] | peak RSS [MB] | nothing written | message |"
echo "|---|---|---|---|---|---|---|"
measure() {  # name, then the vsrrt arguments (outputs, if any, go to $work/out)
  local name=$1
  shift
  local walls=() cpu="" rss=0 code="" message=""
  for ((i = 0; i < runs; i++)); do
    set +e
    /usr/bin/time -o "$work/time" -f '%e %U %S %M' "$vsrrt" "$@" 2> "$work/err" > /dev/null
    code=$?
    set -e
    read -r wall user sys kb < <(tail -1 "$work/time")
    walls+=("$wall")
    cpu=$(echo "$user + $sys" | bc)
    (( kb > rss )) && rss=$kb
  done
  local median
  median=$(printf '%s\n' "${walls[@]}" | sort -n | sed -n "$(( (runs + 1) / 2 ))p")
  local written=yes
  [ -e "$work/out" ] && written="NO: $work/out exists"
  message=$( (grep -v '^Command exited' "$work/err" || true) | head -1 | sed "s|$src/||g; s/|/\\\\|/g")
  echo "| $name | $code | $median | $cpu | $(( rss / 1024 )) | $written | $message |"
  rm -rf "$work/out"
}
f="$src/fuzz/findings"
out=(--out "$work/out")
measure "200-byte binary_compressed PCD claiming 268,435,455 points" segment --cloud \
  "$f/pcd/issue11_points_over_limit.pcd" "${out[@]}"
measure "PCD with WIDTH 4294967296 HEIGHT 4294967296 POINTS 0" segment --cloud \
  "$f/pcd/issue11_dimensions_overflow.pcd" "${out[@]}"
measure "MoveIt scene world: {collision_objects: [42]}" plan --moveit-scene \
  "$f/moveit_scene/issue11_objects_not_maps.yaml" --moveit-request "$work/request.yaml" "${out[@]}"
measure "MoveIt box whose dimensions are not numbers" plan --moveit-scene \
  "$f/moveit_scene/issue11_dimensions_not_numbers.yaml" --moveit-request "$work/request.yaml" "${out[@]}"
measure "(for scale) vsrrt --version" --version
