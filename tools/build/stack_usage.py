"""Worst-case stack depth of a function from GCC's -fstack-usage / -fcallgraph-info=su files.

Usage: python -m tools.build.stack_usage DIR_WITH_CI_FILES [ROOT ...]   (default root: uavjam_step)

Every object compiled with `-fstack-usage -fcallgraph-info=su` leaves a .ci file (VCG graph:
one node per function with its frame size and whether it is static, one edge per call).
The depth of a root is the largest sum of frame sizes along any call path from it, over the
union of the graphs; a dynamic (unbounded) frame, a call through a pointer or a recursion
makes the figure unknown and is reported as an error (exit 1). A callee with no node (libc:
memset, memcpy) counts 0 bytes and is listed.
"""
from __future__ import annotations

import re
import sys
from pathlib import Path

NODE = re.compile(r'node: \{ title: "([^"]+)" label: "([^"]*)"( shape : ellipse)? \}')
EDGE = re.compile(r'edge: \{ sourcename: "([^"]+)" targetname: "([^"]+)"')
SIZE = re.compile(r"\\n(\d+) bytes \(([a-z,]+)\)")


def load(ci_dir: Path) -> tuple[dict[str, tuple[int, str]], dict[str, set[str]]]:
    frames: dict[str, tuple[int, str]] = {}
    calls: dict[str, set[str]] = {}
    for f in sorted(ci_dir.glob("*.ci")):
        for line in f.read_text().splitlines():
            m = NODE.search(line)
            if m and not m.group(3):
                s = SIZE.search(m.group(2))
                frames[m.group(1)] = (int(s.group(1)), s.group(2)) if s else (0, "unknown")
            e = EDGE.search(line)
            if e:
                calls.setdefault(e.group(1), set()).add(e.group(2))
    return frames, calls


def depth(root: str, frames: dict[str, tuple[int, str]], calls: dict[str, set[str]]) -> tuple[int, list[str], set[str], list[str]]:
    memo: dict[str, tuple[int, list[str]]] = {}
    external: set[str] = set()
    problems: list[str] = []

    def go(fn: str, stack: tuple[str, ...]) -> tuple[int, list[str]]:
        if fn in stack:
            problems.append(f"recursion through {fn}")
            return 0, [fn]
        if fn in memo:
            return memo[fn]
        if fn not in frames:
            if fn == "__indirect_call":
                problems.append(f"call through a pointer in {stack[-1]}")
            external.add(fn)
            return 0, [fn]
        size, kind = frames[fn]
        if kind not in ("static", "dynamic,bounded"):  # bounded: the size is its bound
            problems.append(f"{fn}: {kind} frame")
        best, path = 0, []
        for c in sorted(calls.get(fn, ())):
            d, p = go(c, stack + (fn,))
            if d > best:
                best, path = d, p
        memo[fn] = (size + best, [fn] + path)
        return memo[fn]

    total, path = go(root, ())
    return total, path, external, problems


def main(argv: list[str]) -> int:
    if not argv:
        print(__doc__)
        return 2
    frames, calls = load(Path(argv[0]))
    rc = 0
    for root in argv[1:] or ["uavjam_step"]:
        if root not in frames:
            print(f"{root}: no such function in {argv[0]}/*.ci")
            return 1
        total, path, ext, problems = depth(root, frames, calls)
        chain = " -> ".join(f"{p.split(':')[-1]} ({frames[p][0]} B)" if p in frames else p for p in path)
        print(f"stack depth of {root}: {total} bytes (worst path: {chain})")
        if ext:
            print(f"  callees outside the graph (0 B counted): {', '.join(sorted(x.split(':')[-1] for x in ext))}")
        for pr in problems:
            print(f"  unknown: {pr}")
            rc = 1
    return rc


if __name__ == "__main__":
    raise SystemExit(main(sys.argv[1:]))
