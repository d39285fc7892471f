#!/usr/bin/env bash
# Runs every fuzz target of a build-fuzz tree (make fuzz) for SECONDS each,
# JOBS at a time, and fails when one of them found a crash, a leak or a
# time-out (libFuzzer's exit code).
#
#   run-fuzzers.sh BUILD_DIR [SECONDS [JOBS]]      FUZZ_TARGETS="ply pcd" for a subset
#
# Under BUILD_DIR: corpus/TARGET/ (the seeds, then what libFuzzer adds; kept
# between runs), findings/TARGET/ (the inputs that crashed, leaked or timed
# out, kept), logs/TARGET.log, and fuzz-summary.txt: per target the
# executions, executions per second, coverage (cov: edges, ft: features),
# the corpus and the findings, from libFuzzer's final lines.
set -uo pipefail

build=${1:?usage: run-fuzzers.sh BUILD_DIR [SECONDS [JOBS]]}
seconds=${2:-60}
jobs=${3:-1}
root=$(cd "$(dirname "$0")/.." && pwd)
targets=${FUZZ_TARGETS:-$(tr ';' ' ' < "$build/fuzz/targets.txt")}
seeds="$build/fuzz/seeds"
mkdir -p "$build/corpus" "$build/findings" "$build/logs"

# Leaks in Mesa and the other prebuilt libraries are theirs (lsan.supp);
# UBSan stops at the first report in our code.
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=0:print_summary=1}
export LSAN_OPTIONS=${LSAN_OPTIONS:-suppressions=$root/tests/sanitizers/lsan.supp:print_suppressions=0}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-halt_on_error=1:print_stacktrace=1}

run_one() {
  local t=$1 bin="$build/fuzz/pbpr_fuzz_$1"
  local corpus="$build/corpus/$t" found="$build/findings/$t" log="$build/logs/$t.log"
  mkdir -p "$corpus" "$found"
  rm -f "$build/logs/$t.rc"
  # The scratch files the readers are given: memory where there is some.
  local scratch="$build/scratch/$t"
  [ -w /dev/shm ] && scratch="/dev/shm/pbpr-fuzz-$$-$t"
  mkdir -p "$scratch"
  cp -n "$seeds/$t"/* "$corpus/" 2>/dev/null || true
  # -timeout: one input taking longer is a hang; -rss_limit_mb: ASan's
  # shadow included; -max_len stays libFuzzer's guess (4096, or the
  # largest seed).
  PBPR_FUZZ_SCRATCH="$scratch" nice -n "${FUZZ_NICE:-19}" "$bin" -max_total_time="$seconds" \
    -timeout="${FUZZ_TIMEOUT:-10}" -rss_limit_mb="${FUZZ_RSS_MB:-2560}" -dict="$seeds/$t.dict" \
    -artifact_prefix="$found/" -print_final_stats=1 "$corpus" > "$log" 2>&1
  echo $? > "$build/logs/$t.rc"
  rm -rf "$scratch"
}

start=$(date +%s)
running=0
for t in $targets; do
  if [ ! -x "$build/fuzz/pbpr_fuzz_$t" ]; then
    echo "run-fuzzers: $build/fuzz/pbpr_fuzz_$t is missing (build the pbpr_fuzzers target)" >&2
    exit 2
  fi
  echo "run-fuzzers: $t for $seconds s" >&2
  run_one "$t" &
  running=$((running + 1))
  if [ "$running" -ge "$jobs" ]; then
    wait -n
    running=$((running - 1))
  fi
done
wait

failed=0
summary="$build/fuzz-summary.txt"
{
  printf "%-6s %12s %8s %6s %7s %6s %9s  %s\n" target executions exec/s cov ft corpus rss_mb findings
  for t in $targets; do
    log="$build/logs/$t.log"
    rc=$(cat "$build/logs/$t.rc" 2>/dev/null || echo 1)
    final_stat() { grep -oE "stat::$1: +[0-9]+" "$log" | awk '{print $2}' | tail -1; }
    execs=$(final_stat number_of_executed_units)
    speed=$(final_stat average_exec_per_sec)
    rss=$(final_stat peak_rss_mb)
    last=$(grep -E '^#[0-9]+' "$log" | grep -o 'cov: [0-9]* ft: [0-9]* corp: [0-9]*' | tail -1)
    cov=$(echo "$last" | awk '{print $2}')
    ft=$(echo "$last" | awk '{print $4}')
    corp=$(echo "$last" | awk '{print $6}')
    kinds=$(grep -oE '^(==[0-9]+== ?ERROR: [A-Za-z]+: [A-Za-z-]+( on [a-z]+ address)?|pbpr fuzz: .*|ALARM: .*)' "$log" | head -1 | cut -c1-120)
    findings="none"
    if [ "$rc" -ne 0 ]; then
      findings="exit $rc: ${kinds:-see $log}; inputs in $build/findings/$t/"
    fi
    printf "%-6s %12s %8s %6s %7s %6s %9s  %s\n" "$t" "${execs:-?}" "${speed:-?}" "${cov:-?}" \
      "${ft:-?}" "${corp:-?}" "${rss:-?}" "$findings"
  done
  echo "($seconds s a target, $jobs at a time, $(( $(date +%s) - start )) s in all)"
} > "$summary"
cat "$summary"
for t in $targets; do
  [ "$(cat "$build/logs/$t.rc" 2>/dev/null || echo 1)" -eq 0 ] || failed=1
done
exit $failed
