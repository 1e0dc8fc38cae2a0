#!/usr/bin/env bash
# Future work (b) of docs/EXPERIMENTS.md (issue 15): the pedestal camera's pose from the robot's own points.
# The same seeds through `vsrrt batch` five times: no fault; the issue's fixed pose error [0.02, -0.02, 0.01]
# m, [2, -2, 1] deg (30.0 mm, 3.01 deg) without and with `perception: {self_calibrate_camera: true}`; and an
# error of exactly 3 cm and 3 deg in directions drawn per seed (faults: {pedestal_camera_pose_error_random})
# without and with it. Then one table row per setting: outcomes, runs with robot contacts, the calibration's status, the
# camera's pose error after it (median / max), perception's mean box IoU and obstacles on the robot.
# Usage: scripts/experiments/future-self-calibration.sh [BUILD_DIR] [OUT_DIR] [SEEDS]; JOBS (2) and SETTINGS
# (a subset of the five names above, in order) from the environment.
set -euo pipefail
B=${1:-build}; OUT=${2:-out/experiments/self_calibration}; SEEDS=${3:-0-49}
jobs=${JOBS:-2}
X=$B/apps/vsrrt/vsrrt
[ -x "$X" ] || { echo "future-self-calibration: no $X (cmake --build $B --target vsrrt)" >&2; exit 2; }
mkdir -p "$OUT"
fixed='faults: {pedestal_camera_pose_error: [0.02, -0.02, 0.01, 2, -2, 1]}'
drawn='faults: {pedestal_camera_pose_error_random: [0.03, 3]}'
on='perception: {self_calibrate_camera: true}'
printf '{}\n' > "$OUT/none.yaml"
printf '%s\n' "$fixed" > "$OUT/fixed_off.yaml"
printf '%s\n%s\n' "$fixed" "$on" > "$OUT/fixed_on.yaml"
printf '%s\n' "$drawn" > "$OUT/drawn_off.yaml"
printf '%s\n%s\n' "$drawn" "$on" > "$OUT/drawn_on.yaml"
settings=${SETTINGS:-"none fixed_off fixed_on drawn_off drawn_on"}
for setting in $settings; do
  if ! grep -qs '"interrupted": false' "$OUT/$setting/summary.json"; then
    nice -n 10 "$X" batch --seeds "$SEEDS" -j "$jobs" --no-report --config "$OUT/$setting.yaml" --out "$OUT/$setting" \
      > "$OUT/$setting.log" 2>&1 || true
  fi
done
python3 - "$OUT" "$SEEDS" $settings <<'PY'
import glob, json, re, statistics, sys
out, seeds, settings = sys.argv[1], sys.argv[2], sys.argv[3:]
labels = {"none": "no fault", "fixed_off": "fixed error, no correction", "fixed_on": "fixed error, self-calibrated",
          "drawn_off": "3 cm / 3 deg drawn per seed, no correction", "drawn_on": "3 cm / 3 deg drawn per seed, self-calibrated"}
def med_max(v, f):
    return f"{statistics.median(v):{f}} / {max(v):{f}}" if v else "-"
print(f"Seeds {seeds}; configs in {out}/*.yaml.\n")
print("| setting | runs | success | statuses of the others (runs) | runs with contacts (contact steps) | calibration ok "
      "| camera error after, median / max [mm] | [deg] | mean box IoU median | runs with obstacles on the robot |")
print("|---|---|---|---|---|---|---|---|---|---|")
for setting in settings:
    rs = [json.load(open(f)) for f in sorted(glob.glob(f"{out}/{setting}/seed_*/run.json"))]
    if not rs:
        continue
    others = {}
    for j in rs:
        if not j["success"]:
            key = re.sub(r"[0-9.]+", "N", j["status"].split(" (")[0])[:70]
            others[key] = others.get(key, 0) + 1
    calib = [j["camera_calibration"] for j in rs if j.get("camera_calibration")]
    ok = [c for c in calib if c["status"] == "ok"]
    mm = [c["error_after_mm"] for c in ok]
    deg = [c["error_after_deg"] for c in ok]
    iou = [j["perception"]["mean_iou"] for j in rs if j.get("perception") and j["perception"].get("mean_iou") is not None]
    on_robot = sum(1 for j in rs if j.get("perception") and (j["perception"].get("obstacles_on_robot") or 0) > 0)
    print(f"| {labels[setting]} | {len(rs)} | {sum(j['success'] for j in rs)} | "
          f"{', '.join(f'{k} ({v})' for k, v in sorted(others.items())) or '-'} | "
          f"{sum(j['collisions'] > 0 for j in rs)} ({sum(j['collisions'] for j in rs)}) | "
          f"{f'{len(ok)} / {len(calib)}' if calib else '-'} | {med_max(mm, '.3f')} | {med_max(deg, '.4f')} | "
          f"{f'{statistics.median(iou):.3f}' if iou else '-'} | {on_robot} |")
PY
