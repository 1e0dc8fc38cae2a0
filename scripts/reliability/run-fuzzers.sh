#!/usr/bin/env bash
# Runs the libFuzzer harnesses of a fuzz build (make fuzz), one after the other on one core, each for
# SECONDS, and prints one line per harness: executions, exec/s, coverage, peak memory, slowest input and
# findings. Usage: scripts/reliability/run-fuzzers.sh BUILD_DIR SECONDS [HARNESS...] (default: all of
# BUILD_DIR/fuzz/harnesses.txt).
# Each harness starts from fuzz/corpus/<name> and its seed files and keeps what it finds new in
# BUILD_DIR/fuzz/work/<name>/corpus (so a second run goes on from there). Crashes, leaks, timeouts and
# out-of-memory inputs are saved in BUILD_DIR/fuzz/work/<name>/findings/: once fixed, copy each into
# fuzz/findings/<name>/ so that `make test` replays it. Limits (docs/RELIABILITY.md): 2 GB of memory,
# a 10 s timeout, inputs slower than 1 s reported, inputs up to FUZZ_MAX_LEN bytes (default 8192).
# FUZZ_FLAGS adds libFuzzer flags, e.g. FUZZ_FLAGS=-detect_leaks=0 for the mesh harness, whose suppressed
# assimp leak makes libFuzzer scan for leaks after every malformed file (1 exec/s): LeakSanitizer still
# checks the whole run at its exit.
# Exit 1 when any harness had a finding.
set -uo pipefail
if [ $# -lt 2 ]; then
  echo "usage: $0 BUILD_DIR SECONDS [HARNESS...]" >&2
  exit 2
fi
build=$(cd "$1" && pwd)
seconds=$2
shift 2
src=$(cd "$(dirname "$0")/../.." && pwd)
list="$build/fuzz/harnesses.txt"
[ -f "$list" ] || { echo "$0: $list not found (configure with -DVSRRT_FUZZ=ON)" >&2; exit 2; }
max_len=${FUZZ_MAX_LEN:-8192}
export LSAN_OPTIONS="suppressions=$src/scripts/reliability/lsan.supp${LSAN_OPTIONS:+:$LSAN_OPTIONS}"
export VSRRT_FUZZ_SCRATCH=${VSRRT_FUZZ_SCRATCH:-/dev/shm}

# The value of the last "stat::KEY: V" line of a log.
stat() { grep "^stat::$2:" "$1" | tail -1 | awk '{print $2}'; }

failed=0
printf '%-16s %12s %8s %6s %6s %8s %8s %s\n' harness executions exec/s cov ft rss_mb slowest findings
while read -r name seeds; do
  if [ $# -gt 0 ] && ! printf '%s\n' "$@" | grep -qx "$name"; then continue; fi
  work="$build/fuzz/work/$name"
  mkdir -p "$work/corpus" "$work/findings" "$work/seeds"
  for f in $seeds; do [ -f "$f" ] && ln -sf "$f" "$work/seeds/"; done
  dict=()
  [ -f "$src/fuzz/dict/$name.dict" ] && dict=(-dict="$src/fuzz/dict/$name.dict")
  before=$(ls "$work/findings" | wc -l)
  nice -n 10 "$build/fuzz/fuzz_$name" "${dict[@]}" -max_total_time="$seconds" -rss_limit_mb=2048 \
    -malloc_limit_mb=2048 -timeout=10 -report_slow_units=1 -max_len="$max_len" -print_final_stats=1 ${FUZZ_FLAGS:-} \
    -artifact_prefix="$work/findings/" "$work/corpus" "$src/fuzz/corpus/$name" "$work/seeds" \
    > "$work/log.txt" 2>&1
  rc=$?
  after=$(ls "$work/findings" | wc -l)
  done_line=$(grep -E '^#[0-9]+' "$work/log.txt" | tail -1)
  cov=$(sed -n 's/.* cov: \([0-9]*\).*/\1/p' <<<"$done_line")
  ft=$(sed -n 's/.* ft: \([0-9]*\).*/\1/p' <<<"$done_line")
  slowest=$(sed -n 's/^Slowest unit: \([0-9]*\) s.*/\1/p' "$work/log.txt" | sort -n | tail -1)
  printf '%-16s %12s %8s %6s %6s %8s %8s %s\n' "$name" "$(stat "$work/log.txt" number_of_executed_units)" \
    "$(stat "$work/log.txt" average_exec_per_sec)" "${cov:--}" "${ft:--}" "$(stat "$work/log.txt" peak_rss_mb)" \
    "${slowest:-<1}s" "$((after - before)) new (exit $rc)"
  if [ "$rc" -ne 0 ] || [ "$after" -gt "$before" ]; then
    failed=1
    grep -E 'FINDING|ERROR: (libFuzzer|AddressSanitizer|LeakSanitizer)|runtime error|SUMMARY' "$work/log.txt" | head -5 | sed 's/^/    /'
  fi
done < "$list"
exit $failed
