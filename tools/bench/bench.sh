#!/usr/bin/env bash
# make bench, C part: instructions per decision (callgrind; stable) and median wall time of
# uavjam_step with no policy, the int path (Q16 and Q8) and the float32 C path, on the same
# inputs. Writes build/bench/c_policy.json for tools/bench/policy.py (onnxruntime, PyTorch).
# With BENCH_STEP_V3 (the same program linked with the x86-64-v3 build of libuavjam, whose int
# path uses the AVX2 kernel), also the int path of that build.
# Usage: tools/bench/bench.sh BENCH_STEP_BINARY [OUT_JSON] [BENCH_STEP_V3]
set -euo pipefail
bin=$1
json=${2:-build/bench/c_policy.json}
v3=${3:-}
mkdir -p "$(dirname "$json")"
echo "== one decision: uavjam_step (features + scheduling + ledger + filter + forward pass + action), 10 nodes, 2 neighbours, 2 no-fly zones"
echo "   release flags: gcc -O2 -ffp-contract=off -fno-math-errno (no -march: x86-64 baseline, SSE2)"
declare -A instr fwd
# count KEY BINARY LAYOUT POLICY: instructions per decision of uavjam_step (instr[KEY]) and, with a
# policy, of uavjam_policy_forward (fwd[KEY]), over the program's 1000 steps.
count() {
  local key=$1 b=$2 layout=$3 pol=$4 fn total
  for fn in uavjam_step uavjam_policy_forward; do
    [ "$pol" = none ] && [ "$fn" = uavjam_policy_forward ] && continue
    valgrind --tool=callgrind --callgrind-out-file="$out/o" --toggle-collect=$fn "$b" count "$layout" "$pol" >/dev/null 2>"$out/log"
    total=$(grep -E '^(summary|totals):' "$out/o" | tail -1 | awk '{print $2}')
    if [ $fn = uavjam_step ]; then instr["$key"]=$((total / 1000)); else fwd["$key"]=$((total / 1000)); fi
  done
}
if command -v valgrind >/dev/null; then
  out=$(mktemp -d); trap 'rm -rf "$out"' EXIT
  for c in "base none" "ijdef none" "base q16" "base q8" "base f32"; do
    set -- $c
    count "$c" "$bin" "$1" "$2"
  done
  [ -n "$v3" ] && count "v3 q16" "$v3" base q16
else
  echo "valgrind not installed: run make deps"; exit 1
fi
timing=$("$bin" time)
if [ -n "$v3" ]; then
  t3=$("$v3" time | awk '$2 == "base" && $3 == "q16"')
  timing=$(printf '%s\n%s\n' "$timing" "$(echo "$t3" | awk '{$2 = "v3"; print}')")
fi
ns() { echo "$timing" | awk -v l="$1" -v p="$2" '$2 == l && $3 == p {print $5}'; }
printf '\n| case | instructions / decision | of which forward pass | median ns / decision | p10-p90 ns |\n|---|---:|---:|---:|---:|\n'
for c in "base none" "ijdef none" "base q16" "base q8" "base f32"; do
  set -- $c
  row=$(echo "$timing" | awk -v l="$1" -v p="$2" '$2 == l && $3 == p {print $7 "-" $9}')
  printf '| %s layout, %s | %s | %s | %s | %s |\n' "$1" "$2" "${instr[$c]}" "${fwd[$c]:--}" "$(ns "$1" "$2")" "$row"
done
if [ -n "$v3" ]; then
  row=$(echo "$timing" | awk '$2 == "v3" && $3 == "q16" {print $7 "-" $9}')
  printf '| base layout, q16, x86-64-v3 build (AVX2 kernel; -O2 -march=x86-64-v3) | %s | %s | %s | %s |\n' \
    "${instr[v3 q16]}" "${fwd[v3 q16]}" "$(ns v3 q16)" "$row"
fi
echo
echo "int (q16) vs float C: $(awk -v a="${instr[base q16]}" -v b="${instr[base f32]}" 'BEGIN{printf "%.2fx the instructions", a/b}'), $(awk -v a="$(ns base q16)" -v b="$(ns base f32)" 'BEGIN{printf "%.2fx the time", a/b}'); target < 150000 instructions per decision: $([ "${instr[base q16]}" -lt 150000 ] && echo met || echo NOT met)"
cat > "$json" <<J
{"int": {"instructions": ${instr[base q16]}, "forward_instructions": ${fwd[base q16]}, "ns_median": $(ns base q16)},
 "int8": {"instructions": ${instr[base q8]}, "forward_instructions": ${fwd[base q8]}, "ns_median": $(ns base q8)},
 "float": {"instructions": ${instr[base f32]}, "forward_instructions": ${fwd[base f32]}, "ns_median": $(ns base f32)},
 "no_policy": {"instructions": ${instr[base none]}, "ns_median": $(ns base none)},
$( [ -n "$v3" ] && echo " \"int_v3\": {\"instructions\": ${instr[v3 q16]}, \"forward_instructions\": ${fwd[v3 q16]}, \"ns_median\": $(ns v3 q16), \"flags\": \"gcc -O2 -march=x86-64-v3 -ffp-contract=off -fno-math-errno\"},")
 "flags": "gcc -O2 -ffp-contract=off -fno-math-errno", "load": "$(cut -d' ' -f1-3 /proc/loadavg)"}
J
echo "wrote $json"
