#!/usr/bin/env bash
# TAP suite: LCM end to end over udpm on loopback, inside a private network namespace
# (unshare -n: its own lo, multicast routed to it, nothing leaves the machine and
# nothing else on the host sees the traffic). Usage: tests/lcm/run_net.sh BUILD_DIR PYTHON
set -uo pipefail
build=${1:-build}; py=${2:-.venv/bin/python}
url='udpm://239.255.76.67:7667?ttl=0'
if [ "${UJ_LCM_NETNS:-}" != 1 ]; then
  exec unshare -n env UJ_LCM_NETNS=1 bash "$0" "$build" "$py"
fi
ip link set lo up && ip route add 224.0.0.0/4 dev lo || { echo "not ok 1 - network namespace set-up (ip link/route)"; exit 1; }
exec "$py" tests/lcm/lcm_net_tap.py "$build" "$url"
