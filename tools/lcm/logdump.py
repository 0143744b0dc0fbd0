"""Print an LCM log of the ujlcm types as text, one message a line (no network).

    python tools/lcm/logdump.py LOG [--channel UJ_COMMAND] [--limit 20] [--build build]

Each line: log timestamp (s), channel, and the decoded fields (arrays shortened). Messages
of other types or that fail to decode are shown as such. The same decoding lcm-spy does,
for a terminal or a script (e.g. ground truth for plots).
"""
from __future__ import annotations

import argparse
import os
import sys

TYPES = {"UJ_MISSION": "mission_t", "UJ_SENSOR": "sensor_t", "UJ_RADIO": "radio_t", "UJ_COMMAND": "command_t",
         "UJ_TRUTH": "ground_truth_t", "UJ_EPISODE": "episode_summary_t", "UJ_NODE_STATUS": "node_status_t"}


def fmt(v, depth: int = 0) -> str:
    if isinstance(v, (list, tuple)):
        items = [fmt(x, depth + 1) for x in v[:6]]
        return "[" + ", ".join(items) + (", ..." if len(v) > 6 else "") + "]"
    if isinstance(v, float):
        return f"{v:.6g}"
    if hasattr(v, "__slots__"):
        return "{" + ", ".join(f"{k}={fmt(getattr(v, k), depth + 1)}" for k in v.__slots__) + "}"
    return str(v)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("log")
    ap.add_argument("--channel", action="append", help="only these channels (repeatable)")
    ap.add_argument("--limit", type=int, default=0, help="stop after this many lines (0: all)")
    ap.add_argument("--build", default="build")
    a = ap.parse_args()
    import lcm
    sys.path.insert(0, os.path.join(a.build, "lcm", "python"))
    import ujlcm
    n = 0
    t0 = None
    for ev in lcm.EventLog(a.log, "r"):
        if a.channel and ev.channel not in a.channel:
            continue
        t0 = ev.timestamp if t0 is None else t0
        name = TYPES.get(ev.channel)
        try:
            m = getattr(ujlcm, name).decode(ev.data) if name else None
            body = fmt(m) if m is not None else f"<{len(ev.data)} bytes, not a ujlcm channel>"
        except ValueError as e:
            body = f"<does not decode as {name}: {e}>"
        print(f"{(ev.timestamp - t0) * 1e-6:10.6f} {ev.channel:14s} {body}")
        n += 1
        if a.limit and n >= a.limit:
            break
    return 0


if __name__ == "__main__":
    sys.exit(main())
