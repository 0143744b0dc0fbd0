#!/usr/bin/env bash
# make bench, M4 part (make m4-bench): instructions per decision of libuavjam on the
# Cortex-M4F (arm-none-eabi-gcc at M4_OPT, -Os by default: the flight build; hard float, the DSP kernel of policy.c), counted in QEMU
# 7.2 (mps2-an386) by tests/m4/icount.sh: instructions executed in the library and the C
# library's memory helpers, not cycles. K decisions of the inputs of tools/bench/step.c
# (10 nodes, 2 neighbours, 2 no-fly zones), minus the same run without them.
# After K, x86 builds of tools/bench/forward_count.c: their instructions per forward pass
# (callgrind), beside the M4's.
# Usage: tools/bench/m4.sh BENCH.elf [K [FORWARD_COUNT_X86...]]
set -euo pipefail
elf=$1; k=${2:-20}; shift 2 || shift $#
ic() { bash tests/m4/icount.sh "$elf" "$1" 2>/dev/null; }
none=$(( $(ic "step none $k") - $(ic "setup none $k") ))
echo "== one decision on the Cortex-M4F (QEMU mps2-an386, instructions counted by QEMU -singlestep -d exec: instructions, not cycles)"
echo "   arm-none-eabi-gcc $(arm-none-eabi-gcc -dumpversion) ${M4_OPT:--Os} -mcpu=cortex-m4 -mfloat-abi=hard -mfpu=fpv4-sp-d16 -ffp-contract=off; mean of $k decisions"
printf '\n| case (M4) | instructions / decision (uavjam_step) | of which forward pass | instructions / MAC |\n|---|---:|---:|---:|\n'
printf '| base layout, none | %d | - | - |\n' $((none / k))
for p in q16 q8; do
  step=$(( $(ic "step $p $k") - $(ic "setup $p $k") ))
  # fwd: K decisions without a policy (setup + none), then K forward passes
  fwd=$(( $(ic "fwd $p $k") - $(ic "step none $k") ))
  macs=141312
  f=$((fwd / k))
  printf '| base layout, %s | %d | %d | %s |\n' "$p" $((step / k)) "$f" "$(awk -v a="$f" -v b="$macs" 'BEGIN{printf "%.2f", a/b}')"
  [ "$p" = q16 ] && q16f=$f
done
echo
echo "M4 forward pass (q16): target <= 380000 instructions per decision (CMSIS-NN arm_fully_connected_s16, as measured for these layers): $([ "$q16f" -le 380000 ] && echo met || echo NOT met); goal < 300000: $([ "$q16f" -lt 300000 ] && echo met || echo NOT met)"
for b in "$@"; do
  t=$(mktemp)
  valgrind --tool=callgrind --callgrind-out-file="$t" --toggle-collect=uavjam_policy_forward "$b" >/dev/null 2>&1
  total=$(grep -E '^(summary|totals):' "$t" | tail -1 | awk '{print $2}'); rm -f "$t"
  echo "x86 $(basename "$(dirname "$b")") build ($([ "$(basename "$(dirname "$b")")" = v3 ] && echo 'gcc -O2 -march=x86-64-v3, AVX2 kernel' || echo 'gcc -O2, x86-64 baseline SSE2')): $((total / 400)) instructions per forward pass (callgrind, 400 passes), $(awk -v a=$((total / 400)) 'BEGIN{printf "%.2f", a/141312}') per MAC"
done
