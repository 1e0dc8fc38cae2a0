#!/usr/bin/env bash
# Runs every Google Benchmark program pinned to one core and writes JSON next to the console output.
# Usage: scripts/run-benchmarks.sh [BUILD_DIR] [OUT_DIR]
set -euo pipefail
build=${1:-build}
out=${2:-out/bench}
mkdir -p "$out"
for b in "$build"/bench/*_bench; do
  [ -x "$b" ] || continue
  name=$(basename "$b")
  echo "== $name"
  taskset -c 0 "$b" --benchmark_out="$out/$name.json" --benchmark_out_format=json | tee "$out/$name.txt"
done
