#!/usr/bin/env bash
# Records a real run to an LCM log: lcm-logger, uj_node and uj_host as three processes
# over udpm on loopback in a private network namespace. Extra arguments go to uj_host.
# Usage: tools/lcm/record.sh BUILD_DIR LOG [uj_host args...]
#   e.g. tools/lcm/record.sh build tests/data/lcm_run.lcmlog --episodes 1 --jammer continuous
set -euo pipefail
policy=${UJ_LCM_POLICY:-none_d100}  # the onboard policy (libuavjam/policies/<name>.h)
build=$1; log=$2; shift 2
if [ "${UJ_LCM_NETNS:-}" != 1 ]; then exec unshare -n env UJ_LCM_NETNS=1 bash "$0" "$build" "$log" "$@"; fi
ip link set lo up; ip route add 224.0.0.0/4 dev lo
url='udpm://239.255.76.67:7667?ttl=0'
site=$(.venv/bin/python -c 'import lcm, os; print(os.path.dirname(os.path.dirname(lcm.__file__)))')
"$site/bin/lcm-logger" -q -f -l "$url&recv_buf_size=4194304" "$log" & lp=$!
"$build/release/uj_node" --lcm-url "$url" --policy "$policy" > /dev/null & np=$!
sleep 0.5
rc=0
"$build/release/uj_host" --lcm-url "$url" --speed 0 --policy "$policy" --check "$policy" "$@" || rc=$?
sleep 0.3
kill "$np"; wait "$np" || true
kill -INT "$lp"; wait "$lp" || true
echo "lcm_record: $log ($(stat -c %s "$log") bytes), host exit $rc"
exit $rc
