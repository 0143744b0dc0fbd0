#!/usr/bin/env bash
# Node and host as two processes over udpm on loopback (a private network namespace when
# root can make one, else the host's loopback with ttl=0), beside the in-process C path.
#   tools/lcm/run.sh demo  BUILD_DIR [uj_host args...]   SR/DR/TR/CR over LCM and in-process, same seeds
#   tools/lcm/run.sh bench BUILD_DIR [uj_host args...]   round trip per step (median, p99), steps/s
set -euo pipefail
policy=${UJ_LCM_POLICY:-none_d100}  # the onboard policy (libuavjam/policies/<name>.h)
mode=$1; build=$2; shift 2
url='udpm://239.255.76.67:7667?ttl=0'
if [ "${UJ_LCM_NETNS:-}" != 1 ] && [ "$(id -u)" = 0 ] && unshare -n true 2>/dev/null; then
  exec unshare -n env UJ_LCM_NETNS=1 bash "$0" "$mode" "$build" "$@"
fi
if [ "${UJ_LCM_NETNS:-}" = 1 ]; then ip link set lo up; ip route add 224.0.0.0/4 dev lo; where="a private network namespace";
else where="the host's loopback (ttl=0)"; fi
tmp=$(mktemp -d)
"$build/release/uj_node" --lcm-url "$url" --policy "$policy" > "$tmp/node.log" 2>&1 & np=$!
trap 'kill $np 2>/dev/null || true; rm -rf "$tmp"' EXIT
sleep 0.4
case "$mode" in
demo)
  echo "== uj_node (pid $np) and uj_host over udpm in $where"
  "$build/release/uj_host" --lcm-url "$url" --speed 0 --policy "$policy" --check "$policy" --quiet --csv "$tmp/lcm.csv" "$@"
  echo
  "$build/release/uj_host" --inproc "$policy" --quiet --csv "$tmp/c.csv" "$@"
  echo
  if cmp -s "$tmp/lcm.csv" "$tmp/c.csv"; then echo "per-episode outcomes: LCM and in-process C path are bit-identical"
  else echo "per-episode outcomes DIFFER between LCM and the in-process C path"; diff "$tmp/lcm.csv" "$tmp/c.csv" | head; exit 1; fi
  ;;
bench)
  echo "== round trip host -> node -> host per step over udpm in $where (host publishes ground truth too)"
  "$build/release/uj_host" --lcm-url "$url" --speed 0 --policy "$policy" --quiet --stats "$@" | grep -E '^steps'
  echo "== in-process C path (World with the policy onboard), same episodes"
  "$build/release/uj_host" --inproc "$policy" --quiet --stats "$@" | grep -E '^steps'
  echo "== transport alone: node without a policy (uavjam_step observes and hovers), 10 episodes to the horizon"
  kill "$np"; wait "$np" 2>/dev/null || true
  "$build/release/uj_node" --lcm-url "$url" --policy none > "$tmp/node2.log" 2>&1 & np=$!
  sleep 0.4
  "$build/release/uj_host" --lcm-url "$url" --speed 0 --quiet --stats --episodes 10 --no-truth | grep -E '^steps' || true
  ;;
*) echo "usage: tools/lcm/run.sh demo|bench BUILD_DIR [uj_host args]"; exit 2 ;;
esac
