#!/usr/bin/env bash
# Issue 11's fault matrix: each fault (a `faults:` config section, vsrrt/pipeline/faults.h) over SEEDS
# (default 10000-10019, 20 seeds) through `vsrrt batch`, then one table row per fault: successes, the
# statuses the others ended in, collisions, and the largest commanded joint step over velocity limit x
# control period (run.json's max_step_velocity_ratio). Exits 1 when a run crashed, collided or jumped
# (ratio > 1): every run must end in success or a named status, touch nothing, never jump.
# A row may add more of the config after its faults (e.g. the servo's occlusion hold).
# Usage: scripts/reliability/fault-matrix.sh [BUILD_DIR] [OUT_DIR] [FAULT...] (the faults by name, in
# that order; default all); JOBS=2 by default.
set -euo pipefail
src=$(cd "$(dirname "$0")/../.." && pwd)
build=${1:-$src/build}
out=${2:-$build/fault-matrix}
shift $(( $# > 2 ? 2 : $# ))
seeds=${SEEDS:-10000-10019}
jobs=${JOBS:-2}
mkdir -p "$out"

# name | faults section (YAML flow map) [| more of the config, a YAML line]
faults=(
  "none|{}"
  "pedestal camera 1 cm|{pedestal_camera_pose_error: [0.01, 0, 0, 0, 0, 0]}"
  "pedestal camera 2 cm|{pedestal_camera_pose_error: [0.02, 0, 0, 0, 0, 0]}"
  "pedestal camera 5 cm|{pedestal_camera_pose_error: [0.05, 0, 0, 0, 0, 0]}"
  "pedestal camera 1 deg|{pedestal_camera_pose_error: [0, 0, 0, 1, 0, 0]}"
  "pedestal camera 2 deg|{pedestal_camera_pose_error: [0, 0, 0, 2, 0, 0]}"
  "pedestal camera 5 deg|{pedestal_camera_pose_error: [0, 0, 0, 5, 0, 0]}"
  "depth noise x1|{depth_noise_scale: 1}"
  "depth noise x3|{depth_noise_scale: 3}"
  "depth noise x10|{depth_noise_scale: 10}"
  "depth pixels dropped 30 %|{depth_dropout: 0.3}"
  "wrist intrinsics +5 %|{wrist_intrinsics_error: 0.05}"
  "wrist image frozen from image 5|{wrist_image_frozen_after: 5}"
  "actuator lag 50 ms|{actuator_lag_s: 0.05}"
  "actuator bias 0.5 deg|{actuator_bias_deg: 0.5}"
  "stuck joint left_w1|{stuck_joint: left_w1}"
  "unreachable goal|{unreachable_goal: true}"
  "object entering the wrist view, half of it|{wrist_occluder: {start_s: 0.5, duration_s: 1.0, coverage: 0.5}}"
  "object entering the wrist view, all of it|{wrist_occluder: {start_s: 0.5, duration_s: 1.0, coverage: 1.0}}"
  "object entering the wrist view, all of it, hold 3 s|{wrist_occluder: {start_s: 0.5, duration_s: 1.0, coverage: 1.0}}|servo: {servo: {occlusion_hold_s: 3.0}}"
  "texture-less target|{texture_less_target: true}"
  "dropped depth frames 2 of 3|{depth_frames_dropped: 2}"
  "dropped depth frames 3 of 3|{depth_frames_dropped: 3}"
)

bad=0
echo "| fault | success | other statuses (runs) | collisions | crashed | max step / (v_max T) |"
echo "|---|---|---|---|---|---|"
# The faults named on the command line, in that order (default: all).
chosen=()
for entry in "${faults[@]}"; do [ $# -eq 0 ] && chosen+=("$entry"); done
for want in "$@"; do
  found=0
  for entry in "${faults[@]}"; do [ "${entry%%|*}" = "$want" ] && chosen+=("$entry") && found=1; done
  [ $found = 1 ] || { echo "$0: unknown fault '$want'" >&2; exit 2; }
done
for entry in "${chosen[@]}"; do
  IFS='|' read -r name section more <<< "$entry"
  dir="$out/$(echo "$name" | tr ' %+,' '____')"
  printf 'faults: %s\n%s\n' "$section" "$more" > "$dir.yaml"
  # A fault whose batch finished before (summary.json, not interrupted) is tabulated again, not rerun.
  if ! grep -qs '"interrupted": false' "$dir/summary.json"; then
    "$build/apps/vsrrt/vsrrt" batch --seeds "$seeds" -j "$jobs" --no-report --config "$dir.yaml" --out "$dir" \
      > "$dir.log" 2>&1 || true
  fi
  if [ ! -f "$dir/summary.json" ]; then  # the batch did not start (e.g. the program was being relinked)
    echo "| $name | - | the batch did not run: $(tail -1 "$dir.log" | tr '|' '/') | - | - | - |"
    bad=1
    continue
  fi
  row=$(python3 - "$dir" "$name" <<'PY'
import collections, glob, json, re, sys
d, name = sys.argv[1], sys.argv[2]
s = json.load(open(d + "/summary.json"))
statuses = collections.Counter()
ratio = 0.0
for r in s["per_run"]:
    if r["succeeded"]:
        continue
    statuses[re.sub(r"-?\d+(\.\d+)?", "N", r["status"])[:70]] += 1
for f in glob.glob(d + "/seed_*/run.json"):
    ratio = max(ratio, json.load(open(f)).get("max_step_velocity_ratio") or 0.0)
other = "; ".join(f"{k.replace('|', '/')} ({v})" for k, v in statuses.most_common()) or "-"
bad = s["crashed"] + s["internal_errors"] > 0 or s["total_collisions"] > 0 or ratio > 1
print(f"{int(bad)}\t| {name} | {s['succeeded']}/{s['runs']} | {other} | {s['total_collisions']} | "
      f"{s['crashed'] + s['internal_errors']} | {ratio:.3f} |")
PY
)
  [ "${row%%$'\t'*}" = 1 ] && bad=1
  echo "${row#*$'\t'}"
done
exit $bad
