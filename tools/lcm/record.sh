#!/usr/bin/env bash
# Records a real run to an LCM log: lcm-logger, uj_node and uj_host as three processes
# over udpm on loopback in a private network namespace, then checks that the log is whole
# (lcm_replay: every command bit-identical; exit 3 if the logger lost datagrams, and then it
# records again, UJ_LCM_RECORD_TRIES times at most, 3 by default). Extra arguments go to uj_host.
# Usage: tools/lcm/record.sh BUILD_DIR LOG [uj_host args...]
#   e.g. tools/lcm/record.sh build tests/data/lcm_run.lcmlog --episodes 1 --jammer continuous
# The host runs paced, UJ_LCM_SPEED x real time (default 200, as in firmware_sim/README.md's
# by-hand block), so that the logger is not raced by thousands of steps a second.
set -euo pipefail
policy=${UJ_LCM_POLICY:-none_d100}  # the onboard policy (libuavjam/policies/<name>.h)
speed=${UJ_LCM_SPEED:-200}
build=$1; log=$2; shift 2
if [ "${UJ_LCM_NETNS:-}" != 1 ]; then exec unshare -n env UJ_LCM_NETNS=1 bash "$0" "$build" "$log" "$@"; fi
ip link set lo up; ip route add 224.0.0.0/4 dev lo
url='udpm://239.255.76.67:7667?ttl=0'
site=$(.venv/bin/python -c 'import lcm, os; print(os.path.dirname(os.path.dirname(lcm.__file__)))')
# One recording; its exit status is the host's, else the replay's (3: the logger lost datagrams).
record() {
  local rc=0 lp np
  "$site/bin/lcm-logger" -q -f -l "$url&recv_buf_size=4194304" "$log" & lp=$!
  "$build/release/uj_node" --lcm-url "$url" --policy "$policy" > /dev/null & np=$!
  sleep 0.5
  "$build/release/uj_host" --lcm-url "$url" --speed "$speed" --policy "$policy" --check "$policy" "$@" || rc=$?
  sleep 0.3
  kill "$np"; wait "$np" || true
  kill -INT "$lp"; wait "$lp" || true
  echo "lcm_record: $log ($(stat -c %s "$log") bytes), host exit $rc"
  [ "$rc" -eq 0 ] || return "$rc"
  "$build/release/lcm_replay" --quiet "$log" || return $?
}
# UDP on loaded cores may still lose a burst on its way to the logger (about 1 recording in 10
# at a load of 7 on 2 cores, paced or not): such a log is recorded again, at most $tries times.
tries=${UJ_LCM_RECORD_TRIES:-3}
for attempt in $(seq 1 "$tries"); do
  rc=0; record "$@" || rc=$?
  [ "$rc" -eq 3 ] || break
  echo "lcm_record: attempt $attempt of $tries: the logger lost datagrams (the replay exits 3)"
done
[ "$rc" -eq 0 ] || echo "lcm_record: $log is not a whole recording (exit $rc)"
exit "$rc"
