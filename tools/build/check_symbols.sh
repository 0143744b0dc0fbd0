#!/usr/bin/env bash
# Fails unless the static library takes from outside nothing but the allowed
# symbols (compiler-emitted memory helpers): no heap, no stdio, no libm.
# Usage: [NM=arm-none-eabi-nm] tools/build/check_symbols.sh LIB.a [ALLOWED...]
set -euo pipefail
lib=$1; shift
allowed=${*:-memcpy memset memmove}
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
${NM:-nm} -g --defined-only "$lib" | awk 'NF==3 {print $3}' | sort -u > "$tmp/defined"
${NM:-nm} -u "$lib" | awk '{print $2}' | sort -u | comm -23 - "$tmp/defined" > "$tmp/external"
bad=$(grep -vxF -f <(tr ' ' '\n' <<<"$allowed") "$tmp/external" || true)
if [ -n "$bad" ]; then
  echo "check-symbols: $lib needs forbidden symbols:" $bad
  exit 1
fi
echo "check-symbols: $lib needs from outside only:" $(cat "$tmp/external")
