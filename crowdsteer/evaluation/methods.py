"""Every navigation method behind one interface: a controller system per robot.

Names: ``goal`` (naive go-to-goal floor), ``dwa`` (global planner + Dynamic Window Approach),
the learned methods ``crowdsteer``, ``crowdsteer-cpu``, ``lidar`` (Fan et al.), ``depth``
(depth-only ablation of the paper network), ``depth-cpu`` (the same ablation of crowdsteer-cpu),
``crowdsteer-no-osc`` (trained without r_osc) and ``crowdsteer-cpu-ppo`` (its Table 2 twin:
the same random start, seed and PPO budget with r_osc), which load ``models/<name>.pt``
unless a checkpoint is given, and ``policy:PATH`` for any checkpoint. ``teacher`` is the
privileged reference of crowdsteer/learn/teacher.py: it knows every walker's future, so tables
report it as a reference, never as a competitor.
"""

from __future__ import annotations

import difflib
from dataclasses import dataclass
from pathlib import Path

from crowdsteer.errors import InputError
from crowdsteer.world.robots import scenario_limits
from crowdsteer.world.scenario import Scenario

CLASSIC = ("goal", "dwa")
PRIVILEGED = ("teacher",)  # reads the simulator's state: a reference row, not a method
LEARNED = (
    "crowdsteer", "crowdsteer-cpu", "lidar", "depth", "depth-cpu", "crowdsteer-no-osc",
    "crowdsteer-cpu-ppo",
)  # fmt: skip
METHOD_NAMES = CLASSIC + LEARNED + PRIVILEGED
# The architecture behind each learned method name.
ARCHITECTURE = {
    "crowdsteer": "crowdsteer",
    "crowdsteer-cpu": "crowdsteer-cpu",
    "lidar": "lidar",
    "depth": "depth",
    "depth-cpu": "depth-cpu",
    "crowdsteer-no-osc": "crowdsteer-cpu",
    "crowdsteer-cpu-ppo": "crowdsteer-cpu",
}


def models_dir() -> Path:
    import crowdsteer.models

    return Path(crowdsteer.models.__file__).resolve().parent


def default_checkpoint(method: str) -> Path:
    return models_dir() / f"{method}.pt"


@dataclass(frozen=True)
class MethodChoice:
    """A parsed method: name, kind and, when learned, its checkpoint and architecture."""

    name: str
    kind: str  # "goal" | "dwa" | "policy" | "teacher"
    checkpoint: Path | None = None
    architecture: str | None = None


def parse_method(text: str, checkpoint: str | Path | None = None) -> MethodChoice:
    """``goal``, ``dwa``, a learned method name, or ``policy:PATH``; errors are InputErrors."""
    from crowdsteer.learn.checkpoint import CheckpointError

    if text.startswith("policy:"):
        path = Path(text.split(":", 1)[1])
        if checkpoint:
            raise InputError(f"'{text}' names its checkpoint already; drop --checkpoint")
        if not path.is_file():
            raise CheckpointError(path, "no such checkpoint file")
        return MethodChoice(text, "policy", path, None)
    if text in CLASSIC or text in PRIVILEGED:
        if checkpoint:
            raise InputError(f"'{text}' takes no checkpoint (only learned methods do)")
        return MethodChoice(text, text)
    if text in LEARNED:
        path = Path(checkpoint) if checkpoint else default_checkpoint(text)
        if checkpoint and not path.is_file():
            raise CheckpointError(path, "no such checkpoint file")
        if not path.is_file():
            raise CheckpointError(
                path,
                f"no checkpoint for method '{text}' (train one with `crowdsteer train`, "
                f"or pass --checkpoint {text}=PATH)",
            )
        return MethodChoice(text, "policy", path, ARCHITECTURE[text])
    close = difflib.get_close_matches(text, METHOD_NAMES, n=1)
    hint = f"did you mean '{close[0]}'? " if close else ""
    raise InputError(
        f"unknown method '{text}'; {hint}available: {', '.join(METHOD_NAMES)}, policy:CHECKPOINT"
    )


def make_method_controllers(choice: MethodChoice, scenario: Scenario) -> list:
    """One controller system per robot of ``scenario`` (all robots run the same method); none
    for the teacher, which drives the world's command inputs from outside (episode.py)."""
    if choice.kind == "teacher":
        return []
    limits = scenario_limits(scenario)
    n = len(scenario.robots)
    if choice.kind == "goal":
        from crowdsteer.systems.controllers import GoToGoal

        return [GoToGoal(limits) for _ in range(n)]
    if choice.kind == "dwa":
        from crowdsteer.systems.dwa import DwaController
        from crowdsteer.world.builder import static_map_of

        static_map = static_map_of(scenario)
        return [DwaController.for_scenario(scenario, i, static_map) for i in range(n)]
    from crowdsteer.learn.checkpoint import load_policy
    from crowdsteer.systems.policy import PolicyController

    model = load_policy(choice.checkpoint, choice.architecture)
    ls, ds = scenario.sensors.lidar, scenario.sensors.depth
    return [
        PolicyController(
            model, limits, scenario.dt_s, ls.max_range_m, (ds.min_range_m, ds.max_range_m)
        )
        for _ in range(n)
    ]


def sensors_for(controllers: list) -> tuple[bool, bool]:
    """(lidar, depth) the world must simulate for these controllers."""
    lidar = any(c.HasInputPort("ranges") for c in controllers)
    depth = any(c.HasInputPort("depth") for c in controllers)
    return lidar, depth
