#!/usr/bin/env bash
# make m4-size: flash of libuavjam and of one linked policy on the Cortex-M4F, RAM of the
# context, stack of uavjam_step. Reads the minimal application tests/m4/size_app.c linked
# with --gc-sections (its link map says which input each byte of flash came from), the
# size of the context in the M4 build, and the M4 objects' -fstack-usage call graphs.
# Usage: tests/m4/size.sh SIZE_APP.elf SIZE_APP.map CTX_SIZE.o SU_DIR POLICY PYTHON
set -euo pipefail
elf=$1; map=$2; ctxo=$3; su=$4; policy=$5; py=$6
echo "   Cortex-M4F, arm-none-eabi-gcc $(arm-none-eabi-gcc -dumpversion) -mcpu=cortex-m4 -mfloat-abi=hard, --gc-sections: minimal application = start-up + libuavjam + policy $policy + a uavjam_step loop"
# flash bytes per input of the link (.text, .rodata, .data load image), from the map
"$py" - "$map" <<'PY'
import re, sys
sizes = {"lib": 0, "app": 0, "rt": 0}
pending = None
lines = open(sys.argv[1]).read().split("Linker script and memory map", 1)[-1].splitlines()
for line in lines:
    m = re.match(r"^ (\.(?:text|rodata|data)\S*)\s*(.*)$", line)
    if m:
        pending, rest = m.group(1), m.group(2)
        if not rest.strip():
            continue
        line = rest
    elif pending is None or not line.startswith("  "):
        pending = None
        continue
    f = re.match(r"^\s*0x([0-9a-f]+)\s+0x([0-9a-f]+)\s+(\S+)", line)
    if not f or pending is None:
        pending = None
        continue
    size, src = int(f.group(2), 16), f.group(3)
    key = "lib" if "libuavjam.a" in src else "app" if "size_app.o" in src else "rt"
    sizes[key] += size
    pending = None
lib, app = sizes["lib"], sizes["app"]
print(f"  libuavjam (code + constants linked):    {lib:7d} B ({lib / 1024:.1f} KiB)")
print(f"  policy arrays + the application's main: {app:7d} B ({app / 1024:.1f} KiB)")
print(f"  start-up + newlib (memcpy, memset):     {sizes['rt']:7d} B")
tot = lib + app
print(f"  library + one policy:                   {tot:7d} B ({tot / 1024:.1f} KiB) -> target <= 160 KiB: {'met' if tot <= 163840 else 'NOT met'}")
PY
arm-none-eabi-size "$elf" | awk 'NR == 2 {printf "  whole image: text %d B, data %d B (flash %d B = %.1f KiB), bss %d B\n", $1, $2, $1 + $2, ($1 + $2) / 1024, $3}'
ctx=$((16#$(arm-none-eabi-nm -S "$ctxo" | awk '$4 == "uj_size_ctx" {print $2}')))
scr=$((16#$(arm-none-eabi-nm -S "$ctxo" | awk '$4 == "uj_size_scratch" {print $2}')))
echo "  RAM: sizeof(uavjam_ctx_t) = $ctx B on the M4 (of which forward-pass scratch $scr B), no other state"
out=$("$py" -m tools.build.stack_usage "$su" uavjam_step)
echo "  $out" | head -n 1
d=$(echo "$out" | sed -n 's/^stack depth of uavjam_step: \([0-9]*\) bytes.*/\1/p')
echo "  stack of uavjam_step: $d B -> target <= 512 B: $([ "${d:-99999}" -le 512 ] && echo met || echo NOT met)"
