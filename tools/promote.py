"""Make a finished training run a committed policy folder: training/policies/<name>/.

Usage: python -m tools.promote --run DIR --name NAME --what TEXT [--made-by CMD] [--dest training/policies]
       [--note TEXT]... [--jammer]

DIR is a trainer output folder (`python -m uavjam_rl.train --out DIR`, or a matrix store entry
results/matrix/train/<key>-<address>/). Copied: the run's `policy_best.pt` as `teacher.pt` (checked against the
sha256 its provenance.json records), provenance.json, progress.csv, validation.csv, curves.png; written: a
README.md from the provenance (command, stop reason, env steps, updates, wall time, the best and the last
validation). `make qat NAME=<name>` then makes `policy.pt`, the committed int8-grid student, and adds its figures
to provenance.json. A folder whose teacher.pt is already this run's policy_best.pt is left as it is (its student
and QAT figures stay); another policy there is replaced only with --force.

--jammer promotes an intelligent-jammer run (`python -m uavjam_rl.train_jammer`): its `policy_best.pt` becomes
`policy.pt` (no distillation: the jammer's int path is exported from the float network), and the folder also gets
the exported fixed-point header `<name>.h` and the blob `<name>.ujpb` that the world flies (`python -m
uavjam_rl.export ... --blob`, calibrated in the jammer's training world), with the int-vs-float agreement on
jammer states in results/export/<name>.json.
"""
from __future__ import annotations

import argparse
import csv
import json
import shutil
import sys
from pathlib import Path
from typing import Any, Mapping, Sequence

from uavjam_rl import provenance as prov

COPIED = ("provenance.json", "progress.csv", "validation.csv", "curves.png")


def read_validation(path: Path) -> list[dict[str, float]]:
    with open(path, newline="") as f:
        return [{k: float(v) for k, v in row.items() if v not in ("", None)} for row in csv.DictReader(f)]


def _pct(row: Mapping[str, float], key: str) -> str:
    return f"{100 * row[key]:.1f}%" if key in row else "-"


def readme(name: str, what: str, made_by: str, pv: Mapping[str, Any], val: Sequence[Mapping[str, float]],
           notes: Sequence[str]) -> str:
    best, fv = pv["policy_best"], pv["final_validation"]
    scn = pv.get("scenario", {})
    row = next((v for v in val if int(v["env_steps"]) == int(best["env_steps"])), None)
    best_txt = (", ".join(f"{k.upper()} {_pct(row, k)}" for k in ("sr", "dr", "tr", "cr", "nr") if k in row)
                if row else "")
    n_eval = pv.get("args", {}).get("eval_episodes")
    lines = [
        f"# {name}: {what}", "",
        f"Made by `{made_by}` (training/uavjam_rl/train.py); the full command, config, scenario hash, git commit, "
        "env steps and updates are in provenance.json. Promoted by `python -m tools.promote`.", "",
        f"- Command: `{' '.join(['python', *pv['command'][1:]])}`",
        f"- Scenario `{scn.get('path', '?')}` (sha256 {str(scn.get('sha256', '?'))[:16]}...).",
        f"- Stopped by `{pv['stop_reason']}` after {pv['wall_s']:,.0f} s: {pv['env_steps']:,} env steps, "
        f"{pv['updates']:,} gradient updates, {pv['episodes']:,} training episodes.",
        f"- `teacher.pt` is the run's `policy_best.pt` (sha256 {best['sha256'][:16]}...), saved at "
        f"{best['env_steps']:,} env steps ({best['updates']:,} updates): the best validation score (success x data "
        f"ratio) over {n_eval if n_eval else 'the'} greedy episodes of validation seed "
        f"{pv['seeds']['valid_world_seed']:,} in the training world; score {best['score']:.3f}"
        f"{': ' + best_txt if best_txt else ''}.",
        f"- Last validation ({fv['env_steps']:,} env steps): score {fv['score']:.3f}, SR {100 * fv['sr']:.1f}%, "
        f"DR {100 * fv['dr']:.1f}%.",
        f"- `policy.pt`, the committed policy, is the teacher's int8-grid student: `make qat NAME={name}` "
        "(training/uavjam_rl/qat.py; its figures are in the \"qat\" section of provenance.json).",
        *(f"- {n}" for n in notes),
        "- Test episodes (world seed 1000) played no part in any choice.",
        "- progress.csv, validation.csv and curves.png are the logs of that run.", ""]
    return "\n".join(lines)


def promote(run: Path, name: str, what: str, made_by: str, dest: Path, notes: Sequence[str] = (),
            force: bool = False) -> Path:
    pv_path = run / "provenance.json"
    if not pv_path.is_file():
        raise FileNotFoundError(f"{run}: no provenance.json (the training did not finish)")
    pv = json.loads(pv_path.read_text())
    best = pv.get("policy_best") or {}
    if not (run / "policy_best.pt").is_file() or prov.sha256_file(run / "policy_best.pt") != best.get("sha256"):
        raise RuntimeError(f"{run}/policy_best.pt is missing or does not match the sha256 of its provenance.json")
    out = dest / name
    if (out / "teacher.pt").exists():
        if prov.sha256_file(out / "teacher.pt") == best["sha256"]:
            return out  # already promoted: keep its student (policy.pt) and the qat section of its provenance
        if not force:
            raise FileExistsError(f"{out}/teacher.pt exists and is another policy (--force to replace it)")
    out.mkdir(parents=True, exist_ok=True)
    shutil.copyfile(run / "policy_best.pt", out / "teacher.pt")
    for n in COPIED:
        if (run / n).is_file():
            shutil.copyfile(run / n, out / n)
    (out / "policy.pt").unlink(missing_ok=True)  # a stale student of another teacher must not stay
    val = read_validation(run / "validation.csv") if (run / "validation.csv").is_file() else []
    (out / "README.md").write_text(readme(name, what, made_by, pv, val, notes))
    return out


def jammer_readme(name: str, what: str, pv: Mapping[str, Any], agreement: Mapping[str, Any] | None,
                  made_by: str = "make train-jammer") -> str:
    best, fv, fu = pv["policy_best"], pv["final_validation"], pv.get("frozen_uav", {})
    wc = pv.get("world_config", {})
    agree = (f"- The int path (`{name}.h`, `{name}.ujpb`) takes the float network's action on "
             f"{100 * agreement['agree']:.2f}% of {agreement['states']:,} jammer states of greedy rollouts "
             f"(results/export/{name}.json)." if agreement else "")
    lines = [
        f"# {name}: {what}", "",
        f"Made by `{made_by}` (training/uavjam_rl/train_jammer.py); promoted by `python -m tools.promote "
        "--jammer`. The full command, config, scenario hash, git commit, env steps and updates are in provenance.json.",
        "",
        f"- Command: `{' '.join(['python', *pv['command'][1:]])}`",
        f"- Frozen typical UAV: `{fu.get('name', '?')}` (its header flown by libuavjam's C path in the world); "
        f"jammer power {wc.get('jammer_power_w', float('nan')):.6g} W at {wc.get('jammer_altitude_m', '?')} m; "
        f"typical UAV deadline {wc.get('deadline_s', '?')} s, the jammer's {wc.get('jammer_deadline_s', '?')} s.",
        f"- Stopped by `{pv['stop_reason']}` after {pv['wall_s']:,.0f} s: {pv['env_steps']:,} env steps, "
        f"{pv['updates']:,} gradient updates, {pv['episodes']:,} training episodes.",
        f"- `policy.pt` is the run's `policy_best.pt` (sha256 {best['sha256'][:16]}...), saved at "
        f"{best['env_steps']:,} env steps: the highest validation jammer return ({best['jammer_return']:.1f}); the "
        f"typical UAV's SR {100 * best['uav_sr']:.1f}% and DR {100 * best['uav_dr']:.1f}% in that validation.",
        f"- Last validation ({fv['env_steps']:,} env steps): jammer return {fv['jammer_return']:.1f}, mean minimum "
        f"distance to the typical UAV {fv['min_dist_m']:.2f} m, the typical UAV's SR {100 * fv['uav_sr']:.1f}%.",
        f"- `{name}.ujpb` is the blob the world flies (`python -m uavjam_rl.evaluate --uav-jammer "
        f"training/policies/{name}/{name}.ujpb`); its power and deadlines come from provenance.json beside it.",
        *([agree] if agree else []),
        "- Test episodes (world seed 1000) played no part in any choice.",
        "- progress.csv, validation.csv and curves.png are the logs of that run.", ""]
    return "\n".join(lines)


def promote_jammer(run: Path, name: str, what: str, dest: Path, force: bool = False,
                   agreement_states: int = 20000, made_by: str = "make train-jammer") -> Path:
    """An intelligent-jammer run as training/policies/<name>/: policy.pt, the exported header and blob, logs."""
    import subprocess

    pv_path = run / "provenance.json"
    if not pv_path.is_file():
        raise FileNotFoundError(f"{run}: no provenance.json (the training did not finish)")
    pv = json.loads(pv_path.read_text())
    if "frozen_uav" not in pv:
        raise RuntimeError(f"{run}: not a jammer run (its provenance has no frozen_uav); promote it without --jammer")
    best = pv.get("policy_best") or {}
    if not (run / "policy_best.pt").is_file() or prov.sha256_file(run / "policy_best.pt") != best.get("sha256"):
        raise RuntimeError(f"{run}/policy_best.pt is missing or does not match the sha256 of its provenance.json")
    out = dest / name
    if (out / "policy.pt").exists() and prov.sha256_file(out / "policy.pt") != best["sha256"] and not force:
        raise FileExistsError(f"{out}/policy.pt exists and is another policy (--force to replace it)")
    out.mkdir(parents=True, exist_ok=True)
    shutil.copyfile(run / "policy_best.pt", out / "policy.pt")
    for n in COPIED:
        if (run / n).is_file():
            shutil.copyfile(run / n, out / n)
    agreement_json = Path("results/export") / f"{name}.json"
    cmd = [sys.executable, "-m", "uavjam_rl.export", "--policy", str(out / "policy.pt"), "--name", name,
           "--out", str(out / f"{name}.h"), "--blob", str(out / f"{name}.ujpb")]
    if agreement_states > 0:
        cmd += ["--agreement", str(agreement_states), "--agreement-json", str(agreement_json)]
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode != 0:
        raise RuntimeError(f"export failed: {' '.join(cmd)}\n{r.stdout}{r.stderr}")
    agreement = json.loads(agreement_json.read_text()) if agreement_states > 0 and agreement_json.is_file() else None
    (out / "README.md").write_text(jammer_readme(name, what, pv, agreement, made_by))
    return out


def main(argv: Sequence[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="python -m tools.promote", description=__doc__.splitlines()[0])
    src = ap.add_mutually_exclusive_group(required=True)
    src.add_argument("--run", type=Path, help="trainer output folder (has provenance.json)")
    src.add_argument("--matrix", metavar="KEY", help="the experiment matrix's training KEY (e.g. none_d200_s1): its "
                     "newest entry in --store (by the finish time recorded in it)")
    ap.add_argument("--store", type=Path, default=Path("results/matrix"), help="--matrix: the matrix store")
    ap.add_argument("--name", required=True, help="committed policy name, e.g. none_d200")
    ap.add_argument("--what", required=True, help="one line: what the policy is")
    ap.add_argument("--made-by", default="", help="the command that made the run (default: the trainer's)")
    ap.add_argument("--note", action="append", default=[], help="one more README bullet (repeatable)")
    ap.add_argument("--dest", type=Path, default=Path("training/policies"))
    ap.add_argument("--force", action="store_true")
    ap.add_argument("--jammer", action="store_true", help="an intelligent-jammer run (uavjam_rl.train_jammer): "
                    "policy.pt, exported header and blob, agreement in results/export/<name>.json")
    ap.add_argument("--agreement", type=int, default=20000, help="--jammer: int-vs-float agreement states (0: none)")
    a = ap.parse_args(argv)
    if a.matrix:
        from tools.matrix.store import Store
        found = Store(a.store).find_trains(a.matrix)
        if not found:
            print(f"promote: no matrix training {a.matrix} in {a.store}/train (make matrix ONLY={a.matrix})",
                  file=sys.stderr)
            return 2
        a.run = found[0]
    if a.jammer:
        try:
            out = promote_jammer(a.run, a.name, a.what, a.dest, a.force, a.agreement,
                                 a.made_by or "make train-jammer")
        except (OSError, RuntimeError, KeyError, ValueError) as e:
            print(f"promote: {e}", file=sys.stderr)
            return 2
        print(f"wrote {out} (policy.pt, {a.name}.h, {a.name}.ujpb, README.md, logs)")
        return 0
    try:
        made_by = a.made_by or "python -m uavjam_rl.train " + " ".join(
            json.loads((a.run / "provenance.json").read_text())["command"][3:])
        out = promote(a.run, a.name, a.what, made_by, a.dest, a.note, a.force)
    except (OSError, RuntimeError, KeyError, ValueError) as e:
        print(f"promote: {e}", file=sys.stderr)
        return 2
    print(f"wrote {out} (teacher.pt, README.md, logs); next: make qat NAME={a.name}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
