#!/usr/bin/env bash
# Instructions executed inside libuavjam (and the C library's memory helpers it calls) by
# one run of an M4 test image in QEMU: one TB per instruction (-singlestep), the log of
# every executed TB (-d exec,nochain) filtered to the range [__uj_lib_text_start,
# __uj_lib_text_end) of the image (tests/m4/m4.ld), counted. It counts instructions, not
# cycles. Usage: tests/m4/icount.sh IMAGE.elf "COMMAND LINE" -> prints the count
set -euo pipefail
elf=$1; args=$2
nm=${M4_NM:-arm-none-eabi-nm}
lo=$($nm "$elf" | awk '$3 == "__uj_lib_text_start" {print $1}')
hi=$($nm "$elf" | awk '$3 == "__uj_lib_text_end" {print $1}')
[ -n "$lo" ] && [ -n "$hi" ] || { echo "icount: no __uj_lib_text_start/end in $elf" >&2; exit 2; }
last=$(printf '0x%x' $((0x$hi - 1)))
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
mkfifo "$tmp/log"
grep -c '^Trace' < "$tmp/log" > "$tmp/count" &
counter=$!
timeout 600 qemu-system-arm -M mps2-an386 -nographic -monitor none -serial none \
  -semihosting-config enable=on,target=native -singlestep -d exec,nochain -dfilter "0x$lo..$last" \
  -D "$tmp/log" -kernel "$elf" -append "$args" > "$tmp/out"
wait "$counter" || true
cat "$tmp/count"
