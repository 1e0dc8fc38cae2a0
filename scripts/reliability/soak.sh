#!/usr/bin/env bash
# Issue 11's soak: 1,000 random scenes (seeds 10000-10999 by default) through `vsrrt batch` with the
# defaults, then the table for docs/RELIABILITY.md (scripts/reliability/soak_table.py): every run's
# status, crashes, collisions, the success rate, per-run peak memory and the failures grouped by cause.
# Not in CI (about 4 s a run at -j2, so ~70 min of CPU for 1,000).
# Usage: scripts/reliability/soak.sh [BUILD_DIR] [OUT_DIR]; SEEDS=10000-10999 JOBS=2 by default.
set -euo pipefail
src=$(cd "$(dirname "$0")/../.." && pwd)
build=${1:-$src/build}
out=${2:-$build/soak}
seeds=${SEEDS:-10000-10999}
jobs=${JOBS:-2}
set +e
"$build/apps/vsrrt/vsrrt" batch --seeds "$seeds" -j "$jobs" --no-report --out "$out" > "$out.log" 2>&1
code=$?
set -e
echo "batch exit code $code (0: all targets met, 1: a target missed), log $out.log" >&2
python3 "$src/scripts/reliability/soak_table.py" "$out/summary.json"
