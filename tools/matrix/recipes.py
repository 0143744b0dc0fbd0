"""Training recipes of the matrix: a matrix recipe name -> the trainer's command-line flags.

The trainer has named recipes of its own (`python -m uavjam_rl.train --recipe NAME`: ground-d100,
power-d100, fig9, the defaults that made the committed policies and Fig. 9 logs; `--help` lists their
values). A matrix recipe is one of those plus the flags that pick the configuration (defence, scenario,
algorithm). `trainer_args` is the one place that maps a name to flags. The smoke recipes are explicit
flags (a few thousand env steps on a small net). The flags are part of a training's content address
and the trainer's code (its recipe values) is part of the code version, so a change of either retrains.
"""
from __future__ import annotations

DEFAULT_SCENARIO = "firmware_sim/world/scenario_default.json"

# 1024 env steps on a small net: exercises the whole path (train, validate, write) in ~10 s.
_SMOKE: tuple[str, ...] = ("--deadline", "100", "--total-steps", "1024", "--n-envs", "16",
                           "--learning-starts", "256", "--eval-every", "1024", "--eval-episodes", "8",
                           "--log-every", "512", "--checkpoint-every", "100000", "--hidden", "32", "32",
                           "--buffer-capacity", "4096")


def _power(defence: str, p: str) -> tuple[str, ...]:
    return ("--recipe", "power-d100", "--defence", defence,
            "--scenario", f"firmware_sim/world/scenario_node_power_{p}.json")


def _power_v2(defence: str, p: str) -> tuple[str, ...]:
    return ("--recipe", "power", "--defence", defence,
            "--scenario", f"firmware_sim/world/scenario_node_power_{p}_d200.json")


def _defence(attacked: str, *more: str) -> tuple[str, ...]:
    return ("--recipe", "ijdef", "--init-from", f"training/policies/{attacked}/teacher.pt", "--demo", "", *more)


def _jammer(attacked: str, power_w: str) -> tuple[str, ...]:
    return ("--recipe", "jammer", "--uav-policy", attacked, "--power", power_w)


# name -> (flags, expected wall time on one core in s: for ground the 800k env steps at ~860 env steps/s
# (recipe ground's runs stop on total_steps); else the recipe's --max-wall-s (those runs stop on it:
# ~865 env steps/s here, so 1.56M of the 3M steps in 30 min), or for fig9 the mean of the nine committed
# Fig. 9 logs (500k env steps in 191-368 s, mean 299 s); None for the smoke runs)
RECIPES: dict[str, tuple[tuple[str, ...], float | None]] = {
    "none": (("--recipe", "ground", "--defence", "none"), 1000.0),
    "vj": (("--recipe", "ground", "--defence", "vj"), 1000.0),
    "hst": (("--recipe", "ground", "--defence", "hst"), 1000.0),
    # scenario v3 (v2 with the collision term re-weighted): the ground recipe's 800k env steps
    "none_v3": (("--recipe", "ground", "--defence", "none", "--scenario", "firmware_sim/world/scenario_v3.json"), 1000.0),
    "vj_v3": (("--recipe", "ground", "--defence", "vj", "--scenario", "firmware_sim/world/scenario_v3.json"), 1000.0),
    "hst_v3": (("--recipe", "ground", "--defence", "hst", "--scenario", "firmware_sim/world/scenario_v3.json"), 1000.0),
    # the no-defence policy of the ground tables: the ground recipe at twice its budget, 1.6M env steps, in v3
    "none_v3_long": (("--recipe", "ground", "--defence", "none", "--total-steps", "1600000", "--scenario",
                      "firmware_sim/world/scenario_v3.json"), 2000.0),
    # scenario v4 (v3 with the data term alpha1 2) for the defences: the ground recipe's 800k env steps
    "vj_v4": (("--recipe", "ground", "--defence", "vj", "--scenario", "firmware_sim/world/scenario_v4.json"), 1000.0),
    "hst_v4": (("--recipe", "ground", "--defence", "hst", "--scenario", "firmware_sim/world/scenario_v4.json"), 1000.0),
    "none_v1": (("--recipe", "ground-d100", "--defence", "none"), 1800.0),
    "vj_v1": (("--recipe", "ground-d100", "--defence", "vj"), 1800.0),
    "hst_v1": (("--recipe", "ground-d100", "--defence", "hst"), 1800.0),
    "none_p18": (_power("none", "p18"), 1200.0),
    "none_p16": (_power("none", "p16"), 1200.0),
    "hst_p18": (_power("hst", "p18"), 1200.0),
    "hst_p16": (_power("hst", "p16"), 1200.0),
    "none_p18_d200": (_power_v2("none", "p18"), 1000.0),
    "none_p16_d200": (_power_v2("none", "p16"), 1000.0),
    "hst_p18_d200": (_power_v2("hst", "p18"), 1000.0),
    "hst_p16_d200": (_power_v2("hst", "p16"), 1000.0),
    "fig9_d200_dqn": (("--recipe", "fig9-d200", "--algo", "dqn"), 300.0),
    "fig9_d200_ddqn": (("--recipe", "fig9-d200", "--algo", "ddqn"), 300.0),
    "fig9_d200_d3qn": (("--recipe", "fig9-d200", "--algo", "d3qn"), 300.0),
    "fig9_dqn": (("--recipe", "fig9", "--algo", "dqn"), 300.0),
    "fig9_ddqn": (("--recipe", "fig9", "--algo", "ddqn"), 300.0),
    "fig9_d3qn": (("--recipe", "fig9", "--algo", "d3qn"), 300.0),
    "smoke_none": (("--defence", "none", *_SMOKE), None),
    "smoke_hst": (("--defence", "hst", *_SMOKE), None),
    # the defences against the intelligent jammers (mk/defence_train.mk's train-defence J=<k> WARM=1, with the
    # committed vd<k>'s PURSUER and STEPS): recipe ijdef warm-started from the attacked policy's teacher.pt; the
    # task adds --uav-jammer <the matrix jammer's blob>. Expected: the committed vd<k>'s wall time.
    "vd1": (_defence("none_d100", "--pursuer-every", "4", "--total-steps", "1200000"), 1600.0),
    "vd2": (_defence("none_d200"), 600.0),
    "vd3": (_defence("none_d100", "--pursuer-every", "4"), 1150.0),
    "vd4": (_defence("none_d200"), 550.0),
    # Fig. 8 (assumption-1: the jammer sensed everywhere) and Fig. 10 (DQN / DDQN against D3QN = vd2) of the
    # defence against J2: train-defence J=2 WARM=1 ASSUMPTION=1 / ALGO=dqn|ddqn. Expected: ~the committed runs'.
    "vd2_a1": (_defence("none_d200", "--jammer-always-sensed"), 600.0),
    "vd2_dqn": (_defence("none_d200", "--algo", "dqn"), 950.0),
    "vd2_ddqn": (_defence("none_d200", "--algo", "ddqn"), 1050.0),
    "smoke_vd": (("--recipe", "ijdef", "--demo", "", *_SMOKE[2:]), None),
    # the intelligent UAV jammers (python -m uavjam_rl.train_jammer, mk/jammer_train.mk's train-jammer J=<k>):
    # recipe jammer against a committed policy header, at the paper's two powers. Expected: the committed j<k>'s.
    "j1": (_jammer("none_d100", "3.3333333333333335e-4"), 480.0),
    "j2": (_jammer("none_d200", "3.3333333333333335e-4"), 540.0),
    "j3": (_jammer("none_d100", "1e-4"), 480.0),
    "j4": (_jammer("none_d200", "1e-4"), 610.0),
    "smoke_jammer": (("--uav-policy", "pilot", "--total-steps", "1024", "--n-envs", "16", "--learning-starts",
                      "256", "--eval-every", "1024", "--eval-episodes", "8", "--log-every", "512", "--hidden",
                      "32", "32", "--buffer-capacity", "4096"), None),
}
JAMMER_RECIPES: frozenset[str] = frozenset({"j1", "j2", "j3", "j4", "smoke_jammer"})


def trainer_args(recipe: str, seed: int, extra: tuple[str, ...] = ()) -> list[str]:
    """Flags of `python -m uavjam_rl.train` (a jammer recipe: `uavjam_rl.train_jammer`) for one training, without
    --out and --lib (and a defence's --uav-jammer), which the task adds.

    `extra` flags come last, so they override the recipe's (argparse keeps the last value).
    Raises KeyError for an unknown recipe.
    """
    if recipe not in RECIPES:
        raise KeyError(f"unknown recipe {recipe!r} (known: {', '.join(sorted(RECIPES))})")
    return [*RECIPES[recipe][0], "--seed", str(seed), "--threads", "1", "--no-progress", *extra]


def inputs_of(args: list[str] | tuple[str, ...]) -> list[str]:
    """Committed files (repository paths) a training reads besides the scenario: a warm start (--init-from) and
    the frozen policy header a jammer flies against (--uav-policy NAME: libuavjam/policies/NAME.h; 'pilot' is
    the world's scripted pilot, no file). Their sha256 go into the training's address."""
    out = []
    for i, a in enumerate(args[:-1]):
        if a == "--init-from" and args[i + 1]:
            out.append(args[i + 1])
        elif a == "--uav-policy" and args[i + 1] != "pilot":
            out.append(f"libuavjam/policies/{args[i + 1]}.h")
    return out


def scenario_of(args: list[str]) -> str:
    """The scenario file a flag list uses (the last --scenario, else the trainer's default)."""
    out = DEFAULT_SCENARIO
    for i, a in enumerate(args[:-1]):
        if a == "--scenario":
            out = args[i + 1]
    return out


def expected_wall_s(recipe: str) -> float | None:
    """The expected wall time of one training of this recipe on one core (s), None if not known."""
    return RECIPES[recipe][1]
