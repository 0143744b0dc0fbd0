#!/usr/bin/env bash
# make bench: instruction counts (callgrind; stable) and median wall time per uavjam_step.
set -euo pipefail
bin=$1
echo "== uavjam_step without a policy, 10 nodes, 2 neighbours, 2 no-fly zones"
echo "   release flags: gcc -O2 -ffp-contract=off -fno-math-errno (no -march; x86-64 baseline)"
if command -v valgrind >/dev/null; then
  out=$(mktemp -d); trap 'rm -rf "$out"' EXIT
  for layout in base ijdef; do
    valgrind --tool=callgrind --callgrind-out-file="$out/$layout.out" --toggle-collect=uavjam_step \
      "$bin" count "$layout" >/dev/null 2>"$out/$layout.log"
    total=$(grep -E '^(summary|totals):' "$out/$layout.out" | tail -1 | awk '{print $2}')
    echo "callgrind ($layout): $total instructions / 1000 steps = $((total / 1000)) instructions per uavjam_step (target < 20000)"
  done
else
  echo "valgrind not installed: run make deps"
fi
"$bin" time
