#!/usr/bin/env bash
# TAP suite: LCM end to end over udpm on loopback, inside a private network namespace
# (unshare -n: its own lo, multicast routed to it, nothing leaves the machine and nothing
# else on the host sees the traffic). Where no namespace can be made (not root, or a
# container without CAP_SYS_ADMIN) it runs on the host's loopback with ttl=0 and a port of
# its own. Usage: tests/lcm/run_net.sh [BUILD_DIR] [PYTHON]
set -uo pipefail
build=${1:-build}; py=${2:-.venv/bin/python}
if [ "${UJ_LCM_NETNS:-}" = 1 ]; then
  ip link set lo up && ip route add 224.0.0.0/4 dev lo || { echo "not ok 1 - network namespace set-up (ip link/route)"; exit 1; }
  exec "$py" tests/lcm/lcm_net_tap.py "$build" 'udpm://239.255.76.67:7667?ttl=0'
fi
if unshare -n true 2>/dev/null && command -v ip >/dev/null; then
  exec unshare -n env UJ_LCM_NETNS=1 bash "$0" "$build" "$py"
fi
port=$((20000 + $$ % 20000))
echo "# no private network namespace here: host loopback, port $port"
exec "$py" tests/lcm/lcm_net_tap.py "$build" "udpm://239.255.76.67:$port?ttl=0"
