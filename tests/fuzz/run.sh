#!/usr/bin/env bash
# Runs libFuzzer harnesses for a time each and prints TAP (one line per harness, with its
# execution count and executions per second). Each harness reads its committed seeds
# (tests/fuzz/corpus/<name>/) and grows a work corpus in OUT/corpus/<name>/ (never the
# committed one); a crash leaves its input in OUT/ (artifact) and fails the line.
# Usage: tests/fuzz/run.sh SECONDS OUT HARNESS_BINARY...
set -uo pipefail
secs=$1; out=$2; shift 2
n=0; fails=0
for bin in "$@"; do
  name=$(basename "$bin"); name=${name#fuzz_}
  n=$((n + 1))
  mkdir -p "$out/corpus/$name"
  log="$out/$name.log"
  extra=()
  [ "$name" = node ] && extra=(-max_len=65536)
  [ "$name" = blob ] && extra=(-max_len=16384)
  "$bin" -max_total_time="$secs" -print_final_stats=1 -artifact_prefix="$out/$name-" "${extra[@]}" \
    "$out/corpus/$name" "tests/fuzz/corpus/$name" > "$log" 2>&1
  rc=$?
  execs=$(awk '/stat::number_of_executed_units/ {print $NF}' "$log")
  rate=$(awk '/stat::average_exec_per_sec/ {print $NF}' "$log")
  if [ "$rc" -eq 0 ] && [ -n "$execs" ]; then
    echo "ok $n - fuzz_$name: ${secs} s, ${execs} executions, ${rate} exec/s, no failure"
  else
    fails=$((fails + 1))
    echo "not ok $n - fuzz_$name: exit $rc after ${execs:-?} executions; log $log"
    grep -E 'broken promise|ERROR|SUMMARY|Test unit written' "$log" | head -n 8 | sed 's/^/# /'
  fi
done
[ "$fails" -eq 0 ]
