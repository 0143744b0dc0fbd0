#!/usr/bin/env bash
# Runs every CMocka suite given on the command line (TAP output) and the pytest
# suite, then prints one summary line "N passed, N failed". Exit status is
# non-zero if any test failed or any suite crashed.
# Usage: tools/build/run_tests.sh BUILD_DIR PYTHON TEST_BINARY...
set -uo pipefail
build=$1; py=$2; shift 2
logdir="$build/test-logs"; mkdir -p "$logdir"
passed=0; failed=0; crashed=0

for bin in "$@"; do
  variant=$(basename "$(dirname "$(dirname "$bin")")")
  name="$variant/$(basename "$bin")"
  log="$logdir/${variant}_$(basename "$bin").tap"
  CMOCKA_MESSAGE_OUTPUT=TAP "$bin" > "$log" 2>&1
  rc=$?
  p=$(grep -cE '^ok [0-9]+' "$log"); f=$(grep -cE '^not ok [0-9]+' "$log")
  passed=$((passed + p)); failed=$((failed + f))
  if [ "$rc" -ne 0 ] && [ "$f" -eq 0 ]; then
    crashed=$((crashed + 1)); failed=$((failed + 1))
    echo "CRASH $name (exit $rc); log: $log"; tail -n 20 "$log"
  elif [ "$f" -ne 0 ]; then
    echo "FAIL  $name: $p passed, $f failed; log: $log"
    grep -E '^not ok|^#' "$log" | head -n 40
  else
    echo "ok    $name: $p passed"
  fi
done

junit="$logdir/pytest.xml"
rm -f "$junit"
# pytest loads the libraries of this build (unless the environment names others)
babs=$(cd "$build" && pwd)
UAVJAM_LIB="${UAVJAM_LIB:-$babs/release/libuavjam.so}" UAVJAM_WORLD_LIB="${UAVJAM_WORLD_LIB:-$babs/release/libujworld.so}" \
  "$py" -m pytest -q tests/py --junitxml="$junit" -p no:cacheprovider
prc=$?
if [ -f "$junit" ]; then
  read -r pt pf pe ps < <("$py" - "$junit" <<'PY'
import sys, xml.etree.ElementTree as ET
root = ET.parse(sys.argv[1]).getroot()
suites = [root] if root.tag == "testsuite" else list(root)
t = sum(int(s.get("tests", 0)) for s in suites)
f = sum(int(s.get("failures", 0)) for s in suites)
e = sum(int(s.get("errors", 0)) for s in suites)
k = sum(int(s.get("skipped", 0)) for s in suites)
print(t, f, e, k)
PY
)
  passed=$((passed + pt - pf - pe - ps)); failed=$((failed + pf + pe))
  skipped=$ps
else
  skipped=0
fi
if [ "$prc" -ne 0 ] && [ "$prc" -ne 5 ] && [ ! -f "$junit" ]; then failed=$((failed + 1)); fi

echo
echo "$passed passed, $failed failed, $skipped skipped"
[ "$failed" -eq 0 ] && [ "$passed" -gt 0 ]
