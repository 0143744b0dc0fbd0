#!/usr/bin/env bash
# The header of results/bench.txt (make bench): what ran the benchmark, so that every figure below names its
# machine. Only ratios within one run, and instruction counts, compare across machines.
set -u
cpu=$(sed -n 's/^model name[[:space:]]*: //p' /proc/cpuinfo 2>/dev/null | head -n 1)
isa=""
for f in avx2 avx512f avx512_vnni; do grep -qw "$f" /proc/cpuinfo 2>/dev/null && isa="$isa $f"; done
commit=$(git rev-parse --short HEAD 2>/dev/null || echo unknown)
[ -n "$(git status --porcelain --untracked-files=no -- . ':!results/bench.txt' 2>/dev/null)" ] && commit="$commit (work tree differs)"
title=${1:-make bench}
echo "# $title, $(date -u +%Y-%m-%d) UTC, commit $commit"
echo "# CPU: ${cpu:-unknown}, $(nproc) cores, ISA extensions:${isa:- none of avx2/avx512f}"
echo "# $(. /etc/os-release 2>/dev/null && echo "$PRETTY_NAME"), $(gcc --version | head -n 1), load average before: $(cut -d' ' -f1-3 /proc/loadavg)"
echo "# Written by $title (do not edit): seconds vary with the machine and its load; instruction counts (callgrind) are stable."
