#!/usr/bin/env bash
# Future work (d) of docs/EXPERIMENTS.md (issue 15): servoing through occlusion. The same seeds through
# `vsrrt batch` three times: no occluder; an occluder sliding across the whole wrist view mid-servo
# (faults: {wrist_occluder}) with the servo holding up to HOLD seconds (servo.occlusion_hold_s); and the
# same occluder with the default patience (3 images). Then one table row per setting: outcomes, the
# servo's held images, the time to converge and the time lost against the same seed without the
# occluder, and whether the true camera error ever grew past where the servo started (diverged).
# Usage: scripts/experiments/future-occlusion.sh [BUILD_DIR] [OUT_DIR] [SEEDS]; JOBS (2), HOLD (3.0),
# OCCLUDER (the wrist_occluder map) from the environment.
set -euo pipefail
B=${1:-build}; OUT=${2:-out/experiments/occlusion}; SEEDS=${3:-0-19}
jobs=${JOBS:-2}; hold=${HOLD:-3.0}
occluder=${OCCLUDER:-"{start_s: 0.5, duration_s: 1.0, transit_s: 0.2, coverage: 1.0}"}
X=$B/apps/vsrrt/vsrrt
[ -x "$X" ] || { echo "future-occlusion: no $X (cmake --build $B --target vsrrt)" >&2; exit 2; }
mkdir -p "$OUT"
printf '{}\n' > "$OUT/none.yaml"
printf 'faults: {wrist_occluder: %s}\nservo: {servo: {occlusion_hold_s: %s}}\n' "$occluder" "$hold" > "$OUT/hold.yaml"
printf 'faults: {wrist_occluder: %s}\n' "$occluder" > "$OUT/no_hold.yaml"
for setting in none hold no_hold; do
  if ! grep -qs '"interrupted": false' "$OUT/$setting/summary.json"; then
    nice -n 10 "$X" batch --seeds "$SEEDS" -j "$jobs" --no-report --config "$OUT/$setting.yaml" --out "$OUT/$setting" \
      > "$OUT/$setting.log" 2>&1 || true
  fi
done
python3 - "$OUT" "$SEEDS" <<'PY'
import glob, json, os, statistics, sys
out, seeds = sys.argv[1], sys.argv[2]
def runs(setting):
    r = {}
    for f in glob.glob(f"{out}/{setting}/seed_*/run.json"):
        j = json.load(open(f))
        r[j["seed"]] = j
    return r
def med(v):
    return f"{statistics.median(v):.2f}" if v else "-"
def span(v):
    return f"{med(v)} ({min(v):.2f} - {max(v):.2f})" if v else "-"
base = runs("none")
labels = {"none": "no occluder", "hold": "occluder, hold up to HOLD s", "no_hold": "occluder, default patience (3 images)"}
print(f"Seeds {seeds}; occluder and hold: see {out}/hold.yaml.\n")
print("| setting | runs | success | statuses of the others (runs) | collisions | diverged | held images median (min - max) "
      "| time to converge median (min - max) [s] | time lost vs no occluder median (min - max) [s] "
      "| true error growth over the servo's start, max [mm] | final error median / max [mm] | max step / (v_max T) |")
print("|---|---|---|---|---|---|---|---|---|---|---|---|")
for setting in ["none", "hold", "no_hold"]:
    rs = runs(setting)
    if not rs:
        continue
    hold = rs[next(iter(rs))]["parameters"]["servo"]["servo"]["occlusion_hold_s"]
    label = labels[setting].replace("HOLD", f"{hold:g}")
    ok = [j for j in rs.values() if j["success"]]
    others = {}
    for j in rs.values():
        if not j["success"]:
            key = j["status"].split(" after ")[0][:60]
            others[key] = others.get(key, 0) + 1
    held = [j.get("servo_held_images") or 0 for j in rs.values() if j["servo_status"] is not None]
    ttc = [j["time_to_converge_s"] for j in rs.values() if j["time_to_converge_s"] is not None]
    lost = [j["time_to_converge_s"] - base[s]["time_to_converge_s"] for s, j in rs.items()
            if j["time_to_converge_s"] is not None and s in base and base[s]["time_to_converge_s"] is not None]
    growth, diverged = [], 0
    for j in rs.values():
        h = (j.get("servo_history") or {}).get("position_error_mm") or []
        h = [e for e in h if e is not None]
        if h:
            growth.append(max(h) - h[0])
        diverged += j["servo_status"] == "diverging"
    final = [j["final_position_error_mm"] for j in ok]
    other = "; ".join(f"{k} ({v})" for k, v in sorted(others.items(), key=lambda kv: -kv[1])) or "-"
    ratio = max(j["max_step_velocity_ratio"] for j in rs.values())
    print(f"| {label} | {len(rs)} | {len(ok)} | {other} | {sum(j['collisions'] or 0 for j in rs.values())} | {diverged} "
          f"| {span(held)} | {span(ttc)} | {span(lost) if setting != 'none' else '-'} "
          f"| {max(growth):.2f} | {med(final) + ' / ' + format(max(final), '.2f') if final else '-'} | {ratio:.3f} |")
PY
