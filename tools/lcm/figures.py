"""The measured LCM figures, with the commit they were measured at (make lcm-figures).

    python -m tools.lcm.figures BUILD_DIR [--results results/lcm.txt] [--readme firmware_sim/README.md]

Runs, over udpm on loopback in a private network namespace (unshare -n, as tools/lcm/run.sh):
  demo     20 episodes of seed 1000, no jammer, node and host over LCM beside the in-process C path:
           the SR/DR/TR/CR/NR/reward row and whether the per-episode outcomes are bit-identical;
  replay   a fresh log (13 episodes of seed 2024, continuous jammer at (0,0), host paced at 200 x
           real time) through lcm_replay: commands compared and whether all are bit-identical;
  bench    50 episodes as fast as possible with ground truth published: round trip host -> node
           -> host per step (median, p99) and steps/s, the in-process C path beside it;
  transport the node without a policy, 10 episodes: the same figures for LCM alone.
Writes them to the results file (key: value lines, the commit and the machine's load first) and
the table between the lcm-figures markers of the README, so no figure is typed by hand.
"""
from __future__ import annotations

import argparse
import os
import re
import signal
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
URL = "udpm://239.255.76.67:7667?ttl=0"
POLICY = os.environ.get("UJ_LCM_POLICY", "none_d100")
BEGIN = "<!-- lcm-figures: begin (make lcm-figures writes this block from results/lcm.txt) -->"
END = "<!-- lcm-figures: end -->"
STATS = re.compile(r"^steps (\d+) in ([0-9.]+) s: (\d+) steps/s"
                   r"(?:; round trip host->node->host per step: median ([0-9.]+) us, p99 ([0-9.]+) us)?", re.M)


@dataclass
class Stats:
    steps: int
    steps_per_s: int
    median_us: float | None
    p99_us: float | None


def sh(*args: str, timeout: float = 600) -> subprocess.CompletedProcess[str]:
    return subprocess.run(list(args), capture_output=True, text=True, timeout=timeout, cwd=ROOT)


def stats_of(out: str) -> Stats:
    m = STATS.search(out)
    if not m:
        raise RuntimeError(f"no statistics line in:\n{out}")
    med, p99 = m.group(4), m.group(5)
    return Stats(int(m.group(1)), int(m.group(3)), float(med) if med else None, float(p99) if p99 else None)


def table_row(out: str) -> str:
    """The host's | SR | DR | TR | CR | NR | reward | row as 'SR 100.00%, DR ..., reward ...'."""
    rows = [line for line in out.splitlines() if line.startswith("| ") and "%" in line]
    if len(rows) != 1:
        raise RuntimeError(f"no SR/DR table row in:\n{out}")
    cells = [c.strip() for c in rows[0].strip("| ").split("|")]
    return ", ".join(f"{k} {v}" for k, v in zip(("SR", "DR", "TR", "CR", "NR", "reward"), cells))


class Node:
    """uj_node running in the background (stopped with SIGTERM)."""

    def __init__(self, build: str, policy: str):
        self.p = subprocess.Popen([f"{build}/release/uj_node", "--lcm-url", URL, "--policy", policy],
                                  stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, cwd=ROOT)
        time.sleep(0.5)

    def stop(self) -> None:
        self.p.send_signal(signal.SIGTERM)
        self.p.wait(timeout=10)


def host(build: str, *args: str) -> subprocess.CompletedProcess[str]:
    return sh(f"{build}/release/uj_host", *args)


def lcm_logger() -> str:
    import lcm
    return os.path.join(os.path.dirname(os.path.dirname(lcm.__file__)), "bin", "lcm-logger")


def measure(build: str) -> dict[str, str]:
    f: dict[str, str] = {}
    tmp = Path(tempfile.mkdtemp(prefix="uj_lcm_fig_"))
    node = Node(build, POLICY)
    try:
        ep = ("--episodes", "20", "--seed", "1000", "--quiet")
        lc = host(build, "--lcm-url", URL, "--speed", "0", "--policy", POLICY, "--check", POLICY,
                  "--csv", str(tmp / "lcm.csv"), *ep)
        c = host(build, "--inproc", POLICY, "--csv", str(tmp / "c.csv"), *ep)
        same = lc.returncode == 0 and c.returncode == 0 and (tmp / "lcm.csv").read_text() == (tmp / "c.csv").read_text()
        f["demo"] = (f"20 episodes, seed 1000, no jammer, {POLICY}: over LCM {table_row(lc.stdout)}; in-process "
                     f"{table_row(c.stdout)}; per-episode outcomes bit-identical: {'yes' if same else 'NO'}")

        for attempt in range(1, 4):  # a recording that lost datagrams (replay exit 3) is made again
            log = tmp / f"fresh{attempt}.lcmlog"
            logger = subprocess.Popen([lcm_logger(), "-q", "-f", "-l", URL + "&recv_buf_size=4194304", str(log)],
                                      stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
            time.sleep(0.5)
            rec = host(build, "--lcm-url", URL, "--speed", "200", "--policy", POLICY, "--check", POLICY,
                       "--episodes", "13", "--seed", "2024", "--jammer", "continuous", "--quiet")
            time.sleep(0.3)
            logger.send_signal(signal.SIGINT)
            logger.wait(timeout=10)
            rp = sh(f"{build}/release/lcm_replay", str(log))
            if rp.returncode != 3:
                break
        m = re.search(r"(\d+) commands compared( bit-identical)?", rp.stdout)
        whole = rp.returncode == 0 and m is not None and m.group(2) is not None
        f["replay"] = (f"fresh log of 13 episodes, seed 2024, continuous jammer at (0,0), host at 200 x real time "
                       f"(host exit {rec.returncode}, recording {attempt}): {m.group(1) if m else '?'} commands "
                       f"compared; bit-identical: {'yes' if whole else 'NO (replay exit %d)' % rp.returncode}")

        b = stats_of(host(build, "--lcm-url", URL, "--speed", "0", "--policy", POLICY, "--quiet", "--stats",
                          "--episodes", "50", "--seed", "1000").stdout)
        bc = stats_of(host(build, "--inproc", POLICY, "--quiet", "--stats", "--episodes", "50", "--seed", "1000").stdout)
        f["bench"] = (f"50 episodes ({b.steps} steps), ground truth published: round trip median {b.median_us:.0f} us, "
                      f"p99 {b.p99_us:.0f} us; {b.steps_per_s} steps/s over LCM, {bc.steps_per_s} steps/s in-process")
    finally:
        node.stop()
    node = Node(build, "none")
    try:
        t = stats_of(host(build, "--lcm-url", URL, "--speed", "0", "--quiet", "--stats", "--episodes", "10",
                          "--no-truth").stdout)
        f["transport"] = (f"node without a policy, 10 episodes ({t.steps} steps): round trip median {t.median_us:.0f} us, "
                          f"p99 {t.p99_us:.0f} us; {t.steps_per_s} steps/s")
    finally:
        node.stop()
    return f


def header() -> dict[str, str]:
    commit = sh("git", "rev-parse", "--short=12", "HEAD").stdout.strip() or "unknown"
    dirty = sh("git", "status", "--porcelain", "--untracked-files=no", "--", "libuavjam", "firmware_sim").stdout.strip()
    cpu = next((line.split(":", 1)[1].strip() for line in Path("/proc/cpuinfo").read_text().splitlines()
                if line.startswith("model name")), "unknown CPU")
    load = " ".join(Path("/proc/loadavg").read_text().split()[:3])
    return {
        "commit": commit + (" (with uncommitted changes in libuavjam/ or firmware_sim/)" if dirty else ""),
        "date": time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime()),
        "machine": f"{os.cpu_count()} cores, {cpu}, load average {load} at the start",
    }


def readme_block(f: dict[str, str]) -> str:
    rows = [("`make demo-lcm`", f["demo"]), ("replay of a fresh log", f["replay"]),
            ("`make bench-lcm`", f["bench"]), ("`make bench-lcm`, transport alone", f["transport"])]
    lines = [BEGIN, f"Measured at commit {f['commit']}, {f['date']}; {f['machine']} "
             "(results/lcm.txt):", "", "| what | figure |", "| --- | --- |"]
    lines += [f"| {what} | {fig.replace('|', '/')} |" for what, fig in rows]
    return "\n".join(lines + [END])


def write(f: dict[str, str], results: Path, readme: Path | None) -> None:
    results.write_text("# LCM figures: generated by `make lcm-figures` (tools/lcm/figures.py); not edited by hand\n"
                       + "".join(f"{k}: {v}\n" for k, v in f.items()))
    if readme is not None:
        text = readme.read_text()
        if BEGIN not in text or END not in text:
            raise RuntimeError(f"{readme} has no lcm-figures markers")
        head, rest = text.split(BEGIN, 1)
        readme.write_text(head + readme_block(f) + rest.split(END, 1)[1])


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("build")
    p.add_argument("--results", type=Path, default=ROOT / "results" / "lcm.txt")
    p.add_argument("--readme", default=str(ROOT / "firmware_sim" / "README.md"), help="'': leave the README alone")
    a = p.parse_args(argv)
    if os.environ.get("UJ_LCM_NETNS") != "1":
        os.execvp("unshare", ["unshare", "-n", "env", "UJ_LCM_NETNS=1", sys.executable, "-m", "tools.lcm.figures",
                              *(argv if argv is not None else sys.argv[1:])])
    sh("ip", "link", "set", "lo", "up")
    sh("ip", "route", "add", "224.0.0.0/4", "dev", "lo")
    f = header()
    f.update(measure(a.build))
    write(f, a.results, Path(a.readme) if a.readme else None)
    for k, v in f.items():
        print(f"{k}: {v}")
    return 0 if f["demo"].endswith("bit-identical: yes") and f["replay"].endswith("bit-identical: yes") else 1


if __name__ == "__main__":
    sys.exit(main())
