"""Training recipes of the matrix: a recipe name -> the trainer's command-line flags.

The flags are the Makefile's (`train-none` / `train-vj` / `train-hst` with TRAIN_COMMON, `train-power`,
`train-fig9`). `trainer_args` is the one place that maps a name to flags: when the trainer gets named
recipes of its own (`python -m uavjam_rl.train --recipe NAME`), it becomes `["--recipe", name, ...]`
and the table below goes away. The flags are part of a training's content address, so a change of a
recipe retrains it.
"""
from __future__ import annotations

DEFAULT_SCENARIO = "firmware_sim/world/scenario_default.json"

# Makefile TRAIN_COMMON without --seed / --max-wall-s (the seed is the matrix's; the wall limit is per recipe).
_COMMON: tuple[str, ...] = ("--deadline", "100", "--total-steps", "3000000", "--eps-decay-steps", "400000",
                            "--eval-every", "100000", "--reward-scale", "0.1", "--n-step", "3",
                            "--target-sync", "2000", "--replay-ratio", "0.0625")
# Makefile train-fig9: the same agent settings, a 500k env-step budget, validation every 50k, no wall limit.
_FIG9: tuple[str, ...] = ("--defence", "hst", "--deadline", "100", "--total-steps", "500000",
                          "--eps-decay-steps", "400000", "--eval-every", "50000", "--reward-scale", "0.1",
                          "--n-step", "3", "--target-sync", "2000", "--replay-ratio", "0.0625")
# A few thousand env steps on a small net: exercises the whole path (train, validate, write) in ~10 s.
_SMOKE: tuple[str, ...] = ("--deadline", "100", "--total-steps", "2048", "--n-envs", "16",
                           "--learning-starts", "512", "--eval-every", "1024", "--eval-episodes", "16",
                           "--log-every", "512", "--checkpoint-every", "100000", "--hidden", "32", "32",
                           "--buffer-capacity", "10000")


def _power(defence: str, p: str) -> tuple[str, ...]:
    return ("--defence", defence, "--scenario", f"firmware_sim/world/scenario_node_power_{p}.json",
            *_COMMON, "--max-wall-s", "1200")


RECIPES: dict[str, tuple[str, ...]] = {
    "none": ("--defence", "none", *_COMMON, "--max-wall-s", "1800"),
    "vj": ("--defence", "vj", *_COMMON, "--max-wall-s", "1800"),
    "hst": ("--defence", "hst", *_COMMON, "--max-wall-s", "1800"),
    "none_p18": _power("none", "p18"),
    "none_p16": _power("none", "p16"),
    "hst_p18": _power("hst", "p18"),
    "hst_p16": _power("hst", "p16"),
    "fig9_dqn": (*_FIG9, "--algo", "dqn"),
    "fig9_ddqn": (*_FIG9, "--algo", "ddqn"),
    "fig9_d3qn": (*_FIG9, "--algo", "d3qn"),
    "smoke_none": ("--defence", "none", *_SMOKE),
    "smoke_hst": ("--defence", "hst", *_SMOKE),
}


def trainer_args(recipe: str, seed: int, extra: tuple[str, ...] = ()) -> list[str]:
    """Flags of `python -m uavjam_rl.train` for one training (without --out and --lib, which the task adds).

    `extra` flags come last, so they override the recipe's (argparse keeps the last value).
    Raises KeyError for an unknown recipe.
    """
    if recipe not in RECIPES:
        raise KeyError(f"unknown recipe {recipe!r} (known: {', '.join(sorted(RECIPES))})")
    return [*RECIPES[recipe], "--seed", str(seed), "--threads", "1", "--no-progress", *extra]


def scenario_of(args: list[str]) -> str:
    """The scenario file a flag list uses (the last --scenario, else the trainer's default)."""
    out = DEFAULT_SCENARIO
    for i, a in enumerate(args[:-1]):
        if a == "--scenario":
            out = args[i + 1]
    return out


def wall_limit_s(args: list[str]) -> float | None:
    """The --max-wall-s of a flag list (None when the run is bounded by env steps only)."""
    out: float | None = None
    for i, a in enumerate(args[:-1]):
        if a == "--max-wall-s":
            out = float(args[i + 1])
    return out
