#!/usr/bin/env bash
# The bit-identity check of libuavjam (make m4-bitcheck, make test): runs tests/m4/bitcheck.c
# on the M4 (the QEMU command given first) and in each host build given after it, and
# prints TAP: each program's own tests (golden vectors, random models vs the int64
# reference, safe refusals) and, for each host build, that its "hash" lines equal the M4's.
# Usage: tests/m4/compare.sh "QEMU_COMMAND" HOST_BITCHECK...
set -uo pipefail
qemu=$1; shift
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
n=0
tap() { n=$((n + 1)); if [ "$1" = 0 ]; then echo "ok $n - $2"; else echo "not ok $n - $2"; fi; }
# run NAME COMMAND...: output in $tmp/NAME.out, hashes in $tmp/NAME.hash
run() {
  local name=$1; shift
  timeout 600 "$@" > "$tmp/$name.out" 2>&1
  local rc=$? self
  self=$(grep -E '^bitcheck: ' "$tmp/$name.out")
  grep -E '^not ok' "$tmp/$name.out" | sed "s/^/# $name: /"
  grep -E '^hash ' "$tmp/$name.out" > "$tmp/$name.hash"
  [ "$rc" -eq 0 ] && [ -n "$self" ] && [ -s "$tmp/$name.hash" ]
  tap $? "$name: exit $rc, ${self:-no summary (crashed?)}"
  [ -n "$self" ] || tail -n 5 "$tmp/$name.out" | sed 's/^/# /'
}
# shellcheck disable=SC2086
run m4 $qemu
echo "# m4: $(grep -c . "$tmp/m4.hash") hashes, $(grep '^hash total' "$tmp/m4.hash")"
for b in "$@"; do
  name=$(basename "$(dirname "$b")")
  run "$name" "$b"
  if cmp -s "$tmp/m4.hash" "$tmp/$name.hash" && [ -s "$tmp/m4.hash" ]; then
    tap 0 "hashes of $name == M4 ($(grep -c . "$tmp/m4.hash") lines)"
  else
    tap 1 "hashes of $name == M4"
    diff "$tmp/m4.hash" "$tmp/$name.hash" | head -n 20 | sed 's/^/# /'
  fi
done
