#!/usr/bin/env bash
# Integration test of the installed tree (run by make test through mk/install.mk), TAP output:
# make install into BUILD/integration/prefix, then against that tree only (pkg-config):
# the C examples (tools/examples/autopilot.c, fly_policy.c) and the C++17 program (every public header, a flight
# with the compiled-in policy and with its installed blob), both started without LD_LIBRARY_PATH;
# the static link (pkg-config --static); callers built with UAVJAM_MAX_NODES=16 and 64 refused
# with UAVJAM_EABI; make uninstall leaves no file behind.
# Usage: run.sh BUILD_DIR REPO_ROOT
set -uo pipefail
build=$1; root=$2
it="$build/integration"; prefix="$it/prefix"; work="$it/work"
rm -rf "$prefix" "$work"; mkdir -p "$work"
n=0; fails=0
ok() { n=$((n + 1)); echo "ok $n - $1"; }
not_ok() { n=$((n + 1)); fails=$((fails + 1)); echo "not ok $n - $1"; [ -f "$work/log" ] && sed 's/^/# /' "$work/log" | tail -n 30; }
check() { local what=$1; shift; if "$@" > "$work/log" 2>&1; then ok "$what"; else not_ok "$what"; fi; }

check "make install PREFIX=$prefix" make -C "$root" -s --no-print-directory BUILD="$build" install PREFIX="$prefix"
export PKG_CONFIG_PATH="$prefix/lib/pkgconfig"
unset LD_LIBRARY_PATH
ver=$(sed -n 's/^#define UAVJAM_VERSION_\(MAJOR\|MINOR\|PATCH\) \([0-9]*\)$/\2/p' "$root/libuavjam/include/uavjam/config.h" | paste -sd.)
major=${ver%%.*}
check "pkg-config uavjam is version $ver" test "$(pkg-config --modversion uavjam)" = "$ver"
check "libuavjam.so.$ver has SONAME libuavjam.so.$major" \
  bash -c "readelf -d '$prefix/lib/libuavjam.so.$ver' | grep -q 'SONAME.*\\[libuavjam.so.$major\\]'"
check "policy headers, registry and blobs installed" \
  test -f "$prefix/include/uavjam/policies/none_d100.h" -a -f "$prefix/include/uavjam/policies/registry.h" \
       -a -f "$prefix/share/uavjam/policies/none_d100.ujpb" -a -f "$prefix/lib/libuavjam_policies.a"

cflags=$(pkg-config --cflags uavjam); libs=$(pkg-config --libs uavjam)
check "C example builds with \$(pkg-config --cflags --libs uavjam)" \
  cc -std=c99 -Wall -Werror "$root/tools/examples/autopilot.c" $cflags $libs -o "$work/autopilot"
check "C example starts without LD_LIBRARY_PATH and links libuavjam.so.$major" \
  bash -c "ldd '$work/autopilot' | grep -q 'libuavjam.so.$major => $prefix/lib/' && '$work/autopilot' > '$work/c.out'"
check "C example: the ledger subtracts each radio report once" \
  bash -c "grep -c 'err=0' '$work/c.out' | grep -qx 5 && tail -n 1 '$work/c.out' | grep -q 'remaining=22.000'"
check "C example links statically (pkg-config --static, the archive)" \
  cc -std=c99 -Wall -Werror "$root/tools/examples/autopilot.c" $cflags -L"$prefix/lib" -l:libuavjam.a -o "$work/autopilot_static"
check "static C example runs" "$work/autopilot_static"
check "C flight with a policy header (tools/examples/fly_policy.c, README) builds and arrives" \
  bash -c "cc -std=c99 -Wall -Wextra -Werror '$root/tools/examples/fly_policy.c' $cflags $libs -o '$work/fly_policy' && '$work/fly_policy' | tee /dev/stderr | grep -q 'arrived=1'"
# README's "Linking it into autopilot code" snippet, as printed there, with a main that calls it
awk '/^### Linking it into autopilot code/{f=1} f&&/^```c$/{c=1;next} c&&/^```$/{exit} c' "$root/README.md" > "$work/readme_snippet.c"
cat >> "$work/readme_snippet.c" <<'C'
#include <stdio.h>
int main(void) {
  static const float nodes[6][2] = {{-25, -10}, {-10, 15}, {5, -25}, {20, 5}, {25, 25}, {-5, 0}};
  int err = mission_start(nodes, 6);
  printf("README snippet: mission_start = %d (%s)\n", err, uavjam_strerror(err));
  return err != UAVJAM_OK;
}
C
check "README's snippet builds and its mission passes the policy's envelope check" \
  bash -c "cc -std=c99 -Wall -Werror -Wno-unused-variable -Wno-unused-but-set-variable '$work/readme_snippet.c' $cflags $libs -o '$work/readme_snippet' && '$work/readme_snippet'"
check "C++17 program including every public header builds (-Wall -Wextra -Werror -pedantic)" \
  c++ -std=c++17 -Wall -Wextra -Werror -pedantic "$root/tests/integration/autopilot_cpp.cpp" $cflags \
    $(pkg-config --libs uavjam-policies) -o "$work/autopilot_cpp"
check "C++17 program flies the policy from its header and from its installed blob" \
  bash -c "'$work/autopilot_cpp' '$prefix/share/uavjam/policies/none_d100.ujpb' | tee /dev/stderr | grep -q 'blob identical'"
check "registry through pkg-config uavjam-policies" bash -c "printf '#include \"registry.h\"\\n#include <stdio.h>\\nint main(void){return uavjam_policy_find(\"none_d100\") && uavjam_policy_count() >= 3u ? 0 : 1;}\\n' > '$work/reg.c' && cc -std=c99 '$work/reg.c' \$(pkg-config --cflags --libs uavjam-policies) -o '$work/reg' && '$work/reg'"
for nodes in 16 64; do
  check "caller with UAVJAM_MAX_NODES=$nodes is refused (UAVJAM_EABI)" \
    bash -c "cc -std=c99 -Wall -Werror -DUAVJAM_MAX_NODES=$nodes '$root/tests/integration/mismatch.c' $cflags $libs -o '$work/mismatch$nodes' && '$work/mismatch$nodes'"
done
check "make uninstall removes every installed file" \
  bash -c "make -C '$root' -s --no-print-directory BUILD='$build' uninstall PREFIX='$prefix' && test -z \"\$(find '$prefix' -type f -o -type l)\""
echo "1..$n"
[ "$fails" -eq 0 ]
