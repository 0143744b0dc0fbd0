"""LCM end to end, in the private network namespace tests/lcm/run_net.sh makes (TAP output).

Node and host run as separate processes over udpm on loopback (ttl=0):
  1. 20 episodes over LCM: per-episode outcomes (hex floats) and the SR/DR/TR/CR table equal
     the in-process C path on the same seeds, every command bit-equal to the world's own
     uavjam_step (--check), node counters clean; the run's log replays bit-identical.
  2. the committed log (tests/data/lcm_run.lcmlog) replays bit-identical; a tampered copy
     reports its first difference.
  3. faulty messages (tools/lcm/testpub.py) to the ASan/UBSan node: it keeps running, answers
     the valid pairs and counts every fault as firmware_sim/README.md says.
  4. host killed mid-episode: the node waits without spinning (CPU time over 1 s ~ 0), and a
     restarted host completes its episodes with the same outcomes as the C path.
  5. node killed mid-episode and restarted: the host hovers through the outage, retransmits the
     mission with the reports, and the new node picks the episode up.
  6. the "By hand" block of firmware_sim/README.md, run as a bash script: it records, stops its
     processes, and its log replays bit-identical (nothing lost at the paced speed it uses).
  7. the intelligent UAV jammer: the host flies the committed jammer J2 (its blob) in the world and
     publishes its sighting in the sensor message; the node flies the defence pi^Vd_2 (vd2, layout
     ijdef: the jammer track inside libuavjam) against it, every command bit-equal to the world's
     own uavjam_step and the outcomes equal to the in-process C path.
Usage: python tests/lcm/lcm_net_tap.py BUILD_DIR URL
"""
from __future__ import annotations

import os
import signal
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, ROOT)
from tools.lcm import testpub as lcm_testpub  # noqa: E402

BUILD, URL = sys.argv[1], sys.argv[2]
POLICY = os.environ.get("UJ_LCM_POLICY", "none_d100")
REL = os.path.join(BUILD, "release")
ASAN = os.path.join(BUILD, "asan")
N = 0
FAILED = 0
TMP = tempfile.mkdtemp(prefix="uj_lcm_")


def ok(cond: bool, name: str, diag: str = "") -> None:
    global N, FAILED
    N += 1
    if not cond:
        FAILED += 1
    print(f"{'' if cond else 'not '}ok {N} - {name}")
    if not cond and diag:
        for line in diag.strip().splitlines()[-15:]:
            print(f"# {line}")
    sys.stdout.flush()


def lcm_tool(name: str) -> str:
    import lcm
    site = os.path.dirname(os.path.dirname(lcm.__file__))
    return os.path.join(site, "bin", name)


def start_node(binary: str, *extra: str, policy: str = POLICY) -> subprocess.Popen:
    out = open(os.path.join(TMP, f"node_{time.monotonic_ns()}.log"), "w")
    p = subprocess.Popen([binary, "--lcm-url", URL, "--policy", policy, "--status-period-ms", "200", *extra],
                         stdout=out, stderr=subprocess.STDOUT)
    time.sleep(0.4)
    return p


def host(*args: str, timeout: float = 300) -> subprocess.CompletedProcess:
    return subprocess.run([os.path.join(REL, "uj_host"), "--lcm-url", URL, *args], capture_output=True,
                          text=True, timeout=timeout)


def inproc(csv: str, *args: str, policy: str = POLICY) -> subprocess.CompletedProcess:
    return subprocess.run([os.path.join(REL, "uj_host"), "--inproc", policy, "--csv", csv, *args],
                          capture_output=True, text=True, timeout=300)


def table(out: str) -> list[str]:
    return [line for line in out.splitlines() if line.startswith("| ")]


def stop(p: subprocess.Popen) -> int:
    if p.poll() is None:
        p.send_signal(signal.SIGTERM)
        try:
            return p.wait(timeout=10)
        except subprocess.TimeoutExpired:
            p.kill()
            return -9
    return p.returncode


def status_of(pub: lcm_testpub.Pub, seconds: float = 0.6):
    pub.status = None
    pub.pump(seconds)
    return pub.status


def read(path: str) -> str:
    with open(path) as f:
        return f.read()


def cpu_ticks(pid: int) -> int:
    with open(f"/proc/{pid}/stat") as f:
        fields = f.read().rsplit(")", 1)[1].split()
    return int(fields[11]) + int(fields[12])  # utime + stime (fields 14, 15)


def run_20(log: str, speed: str = "200") -> tuple[subprocess.CompletedProcess, object]:
    """20 episodes over LCM with lcm-logger recording; returns the host run, steps, node status.

    The logger runs at a higher CPU priority where that is allowed (root), so that a loaded
    machine starves the simulation rather than the recorder."""
    prio = ["nice", "-n", "-10"] if os.geteuid() == 0 else []
    logger = subprocess.Popen(prio + [lcm_tool("lcm-logger"), "-q", "-f", "-l", URL + "&recv_buf_size=8388608", log],
                              stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    node = start_node(os.path.join(REL, "uj_node"))
    pub = lcm_testpub.Pub(URL, BUILD)
    r = host("--episodes", "20", "--seed", "1000", "--speed", speed, "--policy", POLICY, "--check", POLICY,
             "--csv", os.path.join(TMP, "lcm.csv"))
    st = status_of(pub)
    time.sleep(0.3)
    stop(node)
    logger.send_signal(signal.SIGINT)
    logger.wait(timeout=10)
    return r, st


def test_end_to_end() -> None:
    c = inproc(os.path.join(TMP, "c.csv"), "--episodes", "20", "--seed", "1000")
    ok(c.returncode == 0, "in-process C path: 20 episodes", c.stdout + c.stderr)
    steps = sum(int(line.split(",")[2]) for line in read(os.path.join(TMP, "c.csv")).splitlines()[1:])
    # Recorded paced (200 x real time) so the recorder keeps up: UDP may drop datagrams on their
    # way to lcm-logger when the cores are loaded; the replay then says "log incomplete" (exit 3)
    # and the run is recorded again, at most 4 times.
    for attempt in range(1, 5):
        log = os.path.join(TMP, f"run{attempt}.lcmlog")
        r, st = run_20(log)
        rp = subprocess.run([os.path.join(REL, "lcm_replay"), log], capture_output=True, text=True, timeout=120)
        if rp.returncode != 3:
            break
        print(f"# attempt {attempt}: {rp.stdout.strip().splitlines()[0]}")
    ok(r.returncode == 0, "host over LCM: 20 episodes, no command timeout, no command differing from the onboard check",
       r.stdout + r.stderr)
    same = os.path.exists(os.path.join(TMP, "lcm.csv")) and read(os.path.join(TMP, "lcm.csv")) == read(os.path.join(TMP, "c.csv"))
    ok(same, "per-episode outcomes over LCM equal the C path bit for bit (hex floats)")
    ok(table(r.stdout) == table(c.stdout) and len(table(r.stdout)) == 3, "SR/DR/TR/CR table over LCM equals the C path",
       r.stdout + c.stdout)
    faults = ("malformed", "invalid", "no_mission", "duplicate", "out_of_order", "late", "utime_backwards",
              "unpaired", "pair_timeout", "refused", "mission_refused", "publish_failed")
    ok(st is not None and st.steps == steps and st.missions == 20 and all(getattr(st, f) == 0 for f in faults),
       f"node status: {steps} steps, 20 missions, every fault counter 0",
       "" if st is None else " ".join(f"{f}={getattr(st, f)}" for f in ("steps", "missions") + faults))
    ok(rp.returncode == 0 and f"{steps} commands compared bit-identical" in rp.stdout,
       f"fresh log of this run ({steps} steps) replays bit-identical (attempt {attempt})", rp.stdout + rp.stderr)


def test_committed_log() -> None:
    import lcm
    log = os.path.join(ROOT, "tests", "data", "lcm_run.lcmlog")
    rp = subprocess.run([os.path.join(REL, "lcm_replay"), log], capture_output=True, text=True, timeout=120)
    ok(rp.returncode == 0 and "bit-identical" in rp.stdout, "committed log tests/data/lcm_run.lcmlog replays bit-identical",
       rp.stdout + rp.stderr)
    # tamper: flip the lowest bit of the q field of the 10th command
    bad = os.path.join(TMP, "tampered.lcmlog")
    src, dst = lcm.EventLog(log, "r"), lcm.EventLog(bad, "w", overwrite=True)
    n_cmd = 0
    for ev in src:
        data = ev.data
        if ev.channel == "UJ_COMMAND":
            n_cmd += 1
            if n_cmd == 10:
                off = 8 + 24 + 8 + 8 + 4 + 4 + 4 + 3  # fingerprint, ids, vel, heading_unit, heading_rad, action, sched, last byte of q
                data = data[:off] + bytes([data[off] ^ 1]) + data[off + 1:]
        dst.write_event(ev.timestamp, ev.channel, data)
    src.close()
    dst.close()
    rp = subprocess.run([os.path.join(REL, "lcm_replay"), bad], capture_output=True, text=True, timeout=120)
    ok(rp.returncode == 1 and "first difference" in rp.stdout and "command 10," in rp.stdout and "q:" in rp.stdout,
       "tampered log: the replay reports the first difference (command 10, field q)", rp.stdout + rp.stderr)


    # lossy: drop the 20th sensor report (what a logger losing a datagram leaves)
    lossy = os.path.join(TMP, "lossy.lcmlog")
    src, dst = lcm.EventLog(log, "r"), lcm.EventLog(lossy, "w", overwrite=True)
    n_s = 0
    for ev in src:
        if ev.channel == "UJ_SENSOR":
            n_s += 1
            if n_s == 20:
                continue
        dst.write_event(ev.timestamp, ev.channel, ev.data)
    src.close()
    dst.close()
    rp = subprocess.run([os.path.join(REL, "lcm_replay"), lossy], capture_output=True, text=True, timeout=120)
    ok(rp.returncode == 3 and "log incomplete" in rp.stdout and "seq 19" in rp.stdout,
       "log missing one sensor report: the replay says the log is incomplete (exit 3), not a difference",
       rp.stdout + rp.stderr)


def test_faults() -> None:
    node = start_node(os.path.join(ASAN, "uj_node"), "--pair-timeout-ms", "300")
    pub = lcm_testpub.Pub(URL, BUILD)
    expect = lcm_testpub.fault_sequence(pub, policy=POLICY)
    st = status_of(pub)
    alive = node.poll() is None
    ok(alive, "ASan/UBSan node still running after malformed, truncated, oversized, duplicated, out-of-order, late messages")
    ok(st is not None, "node publishes its status")
    if st is not None:
        for k, v in expect.items():
            ok(getattr(st, k) == v, f"status counter {k} = {v}", f"got {getattr(st, k)}")
    kinds = [(c.seq, c.node_flags) for c in pub.commands if c.episode_id == 4242]
    S, R, M = 1, 2, 4
    ok(kinds == [(0, S), (0, R), (2, S), (4, M), (5, S)],
       "commands: pair 0 stepped, 0 re-sent, 2 stepped, safe hover for the half pair 4, 5 stepped", repr(kinds))
    ok(all(c.flags & 1 for c in pub.commands if c.node_flags == M), "the half-pair command is libuavjam's safe hover")
    rc = stop(node)
    ok(rc == 0, "node exits cleanly on SIGTERM (no sanitizer report)", f"exit {rc}")


def test_host_killed() -> None:
    node = start_node(os.path.join(REL, "uj_node"))
    h = subprocess.Popen([os.path.join(REL, "uj_host"), "--lcm-url", URL, "--episodes", "3", "--speed", "20",
                          "--policy", POLICY, "--quiet"], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    time.sleep(1.5)
    ok(h.poll() is None, "host running mid-episode before the kill")
    h.kill()
    h.wait()
    time.sleep(0.3)
    t0, w0 = cpu_ticks(node.pid), time.monotonic()
    time.sleep(1.0)
    t1, w1 = cpu_ticks(node.pid), time.monotonic()
    hz = os.sysconf("SC_CLK_TCK")
    cpu = (t1 - t0) / hz
    ok(node.poll() is None and cpu <= 0.03, f"host killed: node waits, CPU {cpu:.3f} s over {w1 - w0:.2f} s (<= 0.03 s)")
    r = host("--episodes", "2", "--first-episode", "5", "--speed", "0", "--policy", POLICY, "--check", POLICY,
             "--csv", os.path.join(TMP, "restart.csv"))
    c = inproc(os.path.join(TMP, "restart_c.csv"), "--episodes", "2", "--first-episode", "5")
    ok(r.returncode == 0 and os.path.exists(os.path.join(TMP, "restart.csv"))
       and read(os.path.join(TMP, "restart.csv")) == read(os.path.join(TMP, "restart_c.csv")),
       "restarted host: 2 episodes complete, outcomes equal the C path", r.stdout + r.stderr)
    ok(stop(node) == 0, "node still healthy, exits on SIGTERM")


def test_node_killed() -> None:
    node = start_node(os.path.join(REL, "uj_node"))
    h = subprocess.Popen([os.path.join(REL, "uj_host"), "--lcm-url", URL, "--episodes", "2", "--speed", "20",
                          "--policy", POLICY], stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    time.sleep(1.0)
    node.kill()
    node.wait()
    time.sleep(1.0)
    node = start_node(os.path.join(REL, "uj_node"))
    pub = lcm_testpub.Pub(URL, BUILD)
    out, _ = h.communicate(timeout=120)
    st = status_of(pub)
    ok(h.returncode == 4 and "2 episodes" in out and "timeouts" in out,
       "node killed mid-episode and restarted: the host hovers through the outage (command timeouts, exit 4) "
       "and finishes its episodes", out)
    ok(st is not None and st.missions >= 1 and st.seq_gap >= 1 and st.steps > 0,
       "restarted node took the repeated mission and stepped on (seq_gap counted)",
       "" if st is None else f"missions={st.missions} seq_gap={st.seq_gap} steps={st.steps}")
    ok(stop(node) == 0, "restarted node exits on SIGTERM")


# The defence against the intelligent jammer and the jammer it was trained against (its training power
# and own deadline: training/policies/j2/provenance.json), flown as in Table IX's bold row.
DEFENCE, JAMMER_BLOB = "vd2", os.path.join(ROOT, "training", "policies", "j2", "j2.ujpb")
JAMMER_ARGS = ("--jammer-blob", JAMMER_BLOB, "--jammer-power", "1e-3/3", "--jammer-deadline", "300", "--jammer-reward")


def test_uav_jammer() -> None:
    n = "4"
    c = inproc(os.path.join(TMP, "uav_c.csv"), "--episodes", n, "--seed", "1000", *JAMMER_ARGS, policy=DEFENCE)
    ok(c.returncode == 0, f"in-process C path: {DEFENCE} against the UAV jammer J2, {n} episodes", c.stdout + c.stderr)
    node = start_node(os.path.join(REL, "uj_node"), policy=DEFENCE)
    pub = lcm_testpub.Pub(URL, BUILD)
    r = host("--episodes", n, "--seed", "1000", "--speed", "0", "--policy", DEFENCE, "--check", DEFENCE,
             *JAMMER_ARGS, "--csv", os.path.join(TMP, "uav_lcm.csv"))
    st = status_of(pub)
    ok(r.returncode == 0 and "0 timeouts, 0 differing" in r.stdout,
       f"{DEFENCE} against J2 over LCM: no command timeout, every command bit-equal to the onboard check",
       r.stdout + r.stderr)
    same = os.path.exists(os.path.join(TMP, "uav_lcm.csv")) and \
        read(os.path.join(TMP, "uav_lcm.csv")) == read(os.path.join(TMP, "uav_c.csv"))
    ok(same and table(r.stdout) == table(c.stdout), f"{DEFENCE} against J2: outcomes over LCM equal the C path bit for bit",
       r.stdout + c.stdout)
    steps = sum(int(line.split(",")[2]) for line in read(os.path.join(TMP, "uav_c.csv")).splitlines()[1:])
    ok(st is not None and st.steps == steps and st.missions == int(n) and st.mission_refused == 0,
       f"node status against J2: {steps} steps, {n} missions, none refused (ijdef layout)",
       "" if st is None else f"steps={st.steps} missions={st.missions} refused={st.mission_refused}")
    ok(stop(node) == 0, "node exits on SIGTERM")


README_MARK = "<!-- by-hand block: tests/lcm/lcm_net_tap.py runs it as a script -->"


def readme_block() -> str:
    """The sh block that follows README_MARK in firmware_sim/README.md."""
    text = read(os.path.join(ROOT, "firmware_sim", "README.md"))
    after = text.split(README_MARK, 1)[1]
    return after.split("```sh\n", 1)[1].split("```", 1)[0]


def test_readme_block() -> None:
    work = os.path.join(TMP, "by_hand")
    os.makedirs(work)
    for name in (".venv", "firmware_sim"):  # the block runs from the repository root: what it reads
        os.symlink(os.path.join(ROOT, name), os.path.join(work, name))
    script = os.path.join(work, "by_hand.sh")
    with open(script, "w") as f:
        f.write(readme_block())
    env = dict(os.environ, B=os.path.abspath(REL), U=URL)
    # a log that lost a burst of datagrams on loaded cores replays with exit 3 ("log incomplete");
    # the block is then run again, at most 3 times, as test_end_to_end records again
    for attempt in range(1, 4):
        r = subprocess.run(["bash", script], cwd=work, env=env, capture_output=True, text=True, timeout=120)
        if "log incomplete" not in r.stdout:
            break
        print(f"# by-hand block, attempt {attempt}: the log lost datagrams")
    out = r.stdout + r.stderr
    tables = [line for line in r.stdout.splitlines() if line.startswith("| ") and "%" in line]
    ok(r.returncode == 0 and "commands compared bit-identical" in r.stdout,
       "README's by-hand block as a script: exit 0, its log replays bit-identical (no datagram lost)", out)
    ok(len(tables) == 2 and tables[0] == tables[1] and "0 timeouts, 0 differing" in r.stdout,
       "README's by-hand block: the LCM table equals the in-process one, no timeout, no differing command", out)
    # bash returns only once its `wait` saw the node and the logger end (else the timeout fails it)
    ok(os.path.getsize(os.path.join(work, "run.lcmlog")) > 0 and "uj_node: steps" in read(os.path.join(work, "node.log")),
       "README's by-hand block: both processes stopped by the block (node counters printed on SIGTERM, log closed)", out)


def main() -> int:
    for t in (test_end_to_end, test_committed_log, test_faults, test_host_killed, test_node_killed,
              test_readme_block, test_uav_jammer):
        try:
            t()
        except Exception as e:  # a crash of the harness is a failure, not a silent pass
            ok(False, f"{t.__name__} raised", repr(e))
    print(f"1..{N}")
    return 1 if FAILED else 0


if __name__ == "__main__":
    sys.exit(main())
