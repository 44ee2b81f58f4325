"""Training configuration files (YAML): method, PPO settings, reward, and the curriculum stages.

Validated at load like scenario files: an error names the file, the field and the reason.
Shipped configs live in ``crowdsteer/configs/`` and can be named without a path. A config may
build on another with ``base:`` (``crowdsteer/learn/config_base.py``); ``crowdsteer train
--config X --show-config`` prints what it resolves to.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import MISSING, asdict, dataclass, field, fields, replace
from pathlib import Path
from typing import Any

from crowdsteer.learn.config_base import origin_of, read_with_bases
from crowdsteer.learn.networks import MAX_FRAMES, METHODS
from crowdsteer.learn.ppo import PPOConfig
from crowdsteer.world.config_fields import from_plain, load_section, spec
from crowdsteer.world.procgen import PRESETS, VALIDATION_SEED
from crowdsteer.world.reward import RewardConfig
from crowdsteer.world.scenario import FieldLoader, ScenarioError, expand_scenarios, resolve_scenario

CONFIG_DIR = Path(__file__).resolve().parent.parent / "configs"


EXPERTS = ("dwa", "teacher", "mixed")


class ConfigError(ScenarioError):
    """A training config that cannot be used: ``file: field: reason``."""


@dataclass(frozen=True)
class GeneratedScenes:
    """Procedurally generated training scenes (crowdsteer/world/procgen.py) for a stage: ``count``
    scenes of ``preset`` from generator seed ``seed`` on, replaced by the next ``count`` seeds
    every ``refresh_every`` iterations (0: never), so that a long stage keeps meeting new worlds.
    Seeds stay below ``procgen.VALIDATION_SEED`` (the validation suite's). ``mix_preset``: a
    second preset for the last ``round(count * mix_share)`` seeds of every block;
    ``mix_presets`` instead: several, those seeds taking them in turn."""

    preset: str = spec("train", choices=tuple(sorted(PRESETS)))
    count: int = 16
    seed: int = spec(0, 0)
    refresh_every: int = spec(0, 0)
    mix_preset: str = spec("", choices=tuple(sorted(PRESETS)))
    mix_share: float = spec(0.0, 0.0, 1.0)
    mix_presets: tuple[str, ...] = ()

    def seeds(self, stage_iteration: int) -> range:
        block = stage_iteration // self.refresh_every if self.refresh_every else 0
        first = self.seed + block * self.count
        return range(first, first + self.count)

    def scenes(self, stage_iteration: int) -> list[tuple[str, int]]:
        """(preset, generator seed) of each scene of the block in use at ``stage_iteration``."""
        seeds = self.seeds(stage_iteration)
        mixed = self.mix_presets or ((self.mix_preset,) if self.mix_preset else ())
        k = round(self.count * self.mix_share) if mixed else 0
        first = self.count - k
        return [(self.preset if j < first else mixed[(j - first) % len(mixed)], s)
                for j, s in enumerate(seeds)]  # fmt: skip


@dataclass(frozen=True)
class StageConfig:
    name: str
    scenarios: tuple[str, ...]  # episodes are drawn from these, one diagram each per worker
    iterations: int = spec(MISSING, 1, 1_000_000)
    steps_per_iteration: int = spec(2048, 1, 10**7)  # samples (robot-steps), over all workers
    generated: GeneratedScenes | None = None  # drawn alongside ``scenarios``
    # Where the stage's rollouts run: "batched" (crowdsteer/batched/: ``batch`` episodes stepped
    # together in this process; the default since 2026-12-21) or "drake" (the Diagram, in
    # ``workers`` processes: what a stage with online teacher labels needs). Validation and
    # every evaluation stay in the Diagram either way.
    world: str = spec("batched", choices=("drake", "batched"))
    batch: int = spec(64, 1, 4096)
    # Batched world: episodes still running at the end of an iteration go on in the next one
    # (as a vectorized env's do) instead of every slot restarting, so that a slot's episodes
    # are not cut at steps_per_iteration / batch control steps (256 = 25.6 s at 16384 / 64,
    # shorter than most generated scenes' routes). Off by default: runs before 2026-12-21
    # restarted every slot each iteration.
    carry_episodes: bool = False


@dataclass(frozen=True)
class ValidationConfig:
    """Evaluation of the current policy on held-out scenes during training (model selection):
    every ``every`` iterations (0: never), ``episodes`` per scene from ``seed``; the best mean
    success so far is kept as ``checkpoints/best.pt``. ``average`` > 0: validation (and so
    ``best.pt``) evaluates an exponential moving average of the weights instead, updated after
    every iteration with this decay (0.97: the last ~33 iterations), which smooths the
    policy-to-policy jumps of PPO; training itself always uses the current weights.
    ``keep_snapshots``: every validated policy stays as ``checkpoints/val-NNNNNN.pt`` (weights,
    network, config and counters, no optimizer: ~2.1 MB for crowdsteer-cpu) instead of being
    deleted, so that a candidate other than ``best.pt`` (the best in the walker categories, a
    later look) can still be evaluated; a pack does not carry them."""

    every: int = spec(0, 0)
    scenarios: tuple[str, ...] = ("val-*",)
    episodes: int = 2
    seed: int = spec(7000, 0)
    average: float = spec(0.0, 0.0, 1.0, hi_open=True)
    keep_snapshots: bool = False


@dataclass(frozen=True)
class PretrainConfig:
    """Behaviour cloning of the DWA planner before PPO; ``steps: 0`` (default) disables it."""

    steps: int = spec(0, 0)
    epochs: int = 20
    lr: float = 1e-3
    minibatch: int = 256
    action_noise: float = 0.3
    scenarios: tuple[str, ...] = ()  # default: the first stage's
    # After cloning: the policy's log-std (units of the action limits) at the start of PPO, and
    # how many first PPO iterations fit only the critic (the cloned actor is left untouched).
    log_std: float = -1.0
    value_iterations: int = spec(0, 0)
    # DAgger (Ross et al. 2011) after the first cloning: each round drives the robots with the
    # cloned policy (the expert's action instead with probability dagger_beta**(round + 1)),
    # labels every visited state with the expert's action, and re-fits on all samples so far.
    dagger_rounds: int = spec(0, 0)
    dagger_steps: int = 8000  # samples per round
    dagger_epochs: int = 8  # cloning epochs over the aggregate after each round
    dagger_beta: float = spec(0.5, 0.0, 1.0)
    # Who labels the samples: "dwa" (the DWA baseline, sensor-based), "teacher" (the
    # privileged space-time planner of crowdsteer/learn/teacher.py, which sees the crowd's plans) or
    # "mixed" (the teacher in scenes with pedestrians, DWA in the others).
    expert: str = spec("dwa", choices=EXPERTS)
    # the teacher's clearance kept to walkers, and to walls (m)
    teacher_margin_m: float = spec(0.02, 0.0, 1.0, unit="m")
    teacher_wall_margin_m: float = spec(0.01, 0.0, 1.0, unit="m")
    teacher_sensed_only: bool = False  # the teacher plans only against walkers the lidar sees now
    teacher_constant_velocity: bool = False  # and extrapolates them at their current velocity
    # tie-breaks toward its current turn and speed (teacher.py), keep-right cost per body passed
    teacher_turn_change_weight: float = spec(0.0, 0.0, 10.0, unit="m")
    teacher_v_change_weight: float = spec(0.0, 0.0, 10.0, unit="m")
    teacher_pass_side_weight: float = spec(0.0, 0.0, 10.0, unit="m")


@dataclass(frozen=True)
class NetworkConfig:
    """What the trained network is beyond its method's sensor branches (``networks.py``)."""

    # "sensors" (the paper: the critic has the actor's architecture on the same observation) or
    # "privileged" (asymmetric actor-critic: an MLP critic on the simulator's state of the goal,
    # the nearby walkers and robots and a pooled scan, crowdsteer/learn/privileged.py).
    critic: str = spec("sensors", choices=("sensors", "privileged"))
    # >= 2: the actor's w comes from this many candidate turn rates with a logit each, fitted
    # by multiple-choice imitation (turn_mode_terms: the candidate nearest a label takes it and
    # the logits learn which one wins), so labels that turn left and right in like states are
    # not averaged. Weights without the candidates start them from their mean head's w. 0: off.
    turn_modes: int = spec(
        0, 0, 8, check=lambda n: "must be 0 (off) or 2-8, got 1" if n == 1 else None
    )
    # How many of the latest lidar scans and depth images (one per control step, 0.1 s apart)
    # the actor reads: 3 is the paper's. Weights that read fewer (an init_checkpoint, or a run
    # resumed with a larger value) start the older frames with zero weights, so the network
    # first drives as before (networks.expand_frames).
    frames: int = spec(3, 1, MAX_FRAMES)


@dataclass(frozen=True)
class TrainConfig:
    method: str = spec(MISSING, choices=METHODS)
    stages: tuple[StageConfig, ...]
    seed: int = spec(0, 0, 2**31 - 1)
    workers: int = spec(2, 0, 1024)
    backend: str = spec("local", choices=("local", "serial", "ray"))
    checkpoint_every: int = spec(5, 1, 10**6)
    network: NetworkConfig = field(default_factory=NetworkConfig)
    ppo: PPOConfig = field(default_factory=PPOConfig)
    reward: RewardConfig = field(default_factory=RewardConfig)
    init_checkpoint: str | None = None  # start the first stage from these weights
    pretrain: PretrainConfig = field(default_factory=PretrainConfig)
    validation: ValidationConfig = field(default_factory=ValidationConfig)
    source: str = ""

    def to_dict(self) -> dict:
        d = asdict(self)
        d["stages"] = [asdict(s) | {"scenarios": list(s.scenarios)} for s in self.stages]
        d["pretrain"]["scenarios"] = list(self.pretrain.scenarios)
        d["validation"]["scenarios"] = list(self.validation.scenarios)
        return d

    @property
    def total_iterations(self) -> int:
        return sum(s.iterations for s in self.stages)


def resolve_config(name_or_path: str | Path) -> Path:
    p = Path(name_or_path)
    if p.suffix in (".yaml", ".yml") or p.is_file():
        if not p.is_file():
            raise ConfigError(str(p), "", "config file not found")
        return p
    shipped = CONFIG_DIR / f"{name_or_path}.yaml"
    if shipped.is_file():
        return shipped
    names = ", ".join(sorted(x.stem for x in CONFIG_DIR.glob("*.yaml")))
    raise ConfigError(str(name_or_path), "", f"no such config file or shipped config ({names})")


def _scenario_names(ld: FieldLoader, names: Any, f: str) -> None:
    """Every entry of ``names`` (a list) names a shipped scenario or a scenario file."""
    if not isinstance(names, list):
        raise ld.err(f, "expected a list of scenario names")
    for j, name in enumerate(names):
        ld.string(name, f"{f}[{j}]")
        try:
            resolve_scenario(name)
        except ScenarioError as exc:
            raise ld.err(f"{f}[{j}]", exc.reason) from None


def _scenario_list(
    ld: FieldLoader, v: Any, f: str, default: list, patterns: bool = False
) -> tuple[str, ...]:
    """A scenario name or a list of them, each resolved; with ``patterns``, names such as
    ``val-*`` stand for every shipped scenario they match."""
    names = default if v is None else ([v] if isinstance(v, str) else v)
    if patterns and isinstance(names, list):
        try:
            names = expand_scenarios(names)
        except ScenarioError as exc:
            raise ld.err(f, exc.reason) from None
    _scenario_names(ld, names, f)
    return tuple(names)


def load_train_config(name_or_path: str | Path, overrides: dict | None = None) -> TrainConfig:
    """The training config of a file or shipped config name, every field checked against its
    declaration (``spec`` beside the field) and the relations between fields checked below."""
    path = resolve_config(name_or_path)
    src = str(path)
    raw, origins = read_with_bases(path, resolve_config, ConfigError)
    raw.update(overrides or {})
    ld = FieldLoader(src, path.parent)
    origin = origin_of(origins, src)  # an inherited field's error names its base's file
    ld.err = lambda f, reason: ConfigError(origin(f), f, reason)  # type: ignore[method-assign]
    sections = {"stages", "network", "ppo", "reward", "pretrain", "validation", "source"}
    top = load_section(ld, TrainConfig, raw, "", skip=frozenset(sections),
                       required=frozenset({"method", "stages"}),
                       extra={"stages": ()})  # fmt: skip
    if "source" in raw:
        raise ld.err("source", "set by the loader (the file's path), not by a config")
    if not isinstance(raw["stages"], list) or not raw["stages"]:
        raise ld.err("stages", "expected a non-empty list of stages")
    stages = tuple(_stage(ld, s, f"stages[{i}]") for i, s in enumerate(raw["stages"]))
    net = load_section(ld, NetworkConfig, raw.get("network", {}), "network")
    ppo = load_section(ld, PPOConfig, raw.get("ppo", {}), "ppo")
    pre_raw = raw.get("pretrain", {})
    pre = load_section(ld, PretrainConfig, pre_raw, "pretrain", skip=frozenset({"scenarios"}),
                       extra={"scenarios": _scenario_list(ld, pre_raw.get("scenarios"),
                                                          "pretrain.scenarios", [])})  # fmt: skip
    reward = load_section(ld, RewardConfig, raw.get("reward", {}), "reward")
    val_raw = raw.get("validation", {})
    val = load_section(ld, ValidationConfig, val_raw, "validation", skip=frozenset({"scenarios"}),
                       extra={"scenarios": _scenario_list(ld, val_raw.get("scenarios"),
                                                          "validation.scenarios", ["val-*"],
                                                          patterns=True)})  # fmt: skip
    _check_relations(ld.err, net, ppo, pre, stages, top.init_checkpoint)
    return replace(top, stages=stages, network=net, ppo=ppo, reward=reward, pretrain=pre,
                   validation=val, source=src)  # fmt: skip


def _stage(ld: FieldLoader, s: Any, f: str) -> StageConfig:
    s = ld.mapping(s, f, {x.name for x in fields(StageConfig)}, {"name", "iterations"})
    raw_gen = s.get("generated")  # null: no block, as the checkpoint's plain data writes it
    gen = None if raw_gen is None else _generated(ld, raw_gen, f"{f}.generated")
    if not s.get("scenarios") and gen is None:
        raise ld.err(f"{f}.scenarios", "expected a scenario name or a list of them "
                     "(or a 'generated' block)")  # fmt: skip
    scen = _scenario_list(ld, s.get("scenarios"), f"{f}.scenarios", [])
    return load_section(ld, StageConfig, s, f, skip=frozenset({"scenarios", "generated"}),
                        extra={"scenarios": scen, "generated": gen})  # fmt: skip


def _check_relations(
    err: Callable[[str, str], ConfigError],
    net: NetworkConfig,
    ppo: PPOConfig,
    pre: PretrainConfig,
    stages: tuple = (),
    init_checkpoint: str | None = None,
) -> None:
    """What one field needs of another (each field's own range is its ``spec``'s)."""
    if ppo.label_near_walker_m and not ppo.label_every:
        raise err("ppo.label_near_walker_m", "adds labels to the online ones: set "
                  "ppo.label_every too")  # fmt: skip
    if ppo.aux_walker_coef and (net.critic != "privileged" or not ppo.label_buffer):
        raise err("ppo.aux_walker_coef", "its targets are the privileged vectors "
                  "a label buffer keeps: set network.critic: privileged and "
                  "ppo.label_buffer")  # fmt: skip
    if ppo.label_every and pre.expert != "teacher":
        raise err("ppo.label_every", "online labels come from the teacher: set "
                  "pretrain.expert: teacher")  # fmt: skip
    if pre.dagger_rounds and not pre.steps:
        raise err("pretrain.dagger_rounds", "needs pretrain.steps > 0 (DAgger "
                  "starts from a cloned policy)")  # fmt: skip
    if ppo.anchor_coef and not (ppo.anchor_checkpoint or init_checkpoint):
        raise err("ppo.anchor_coef", "needs a reference policy: set "
                  "ppo.anchor_checkpoint or init_checkpoint")  # fmt: skip
    if ppo.anchor_coef and (ppo.label_every or ppo.label_buffer):
        raise err("ppo.anchor_coef", "labels every sample with the reference "
                  "policy: not with ppo.label_every / label_buffer")  # fmt: skip
    batched = [i for i, s in enumerate(stages) if s.world == "batched"]
    carried = [i for i, s in enumerate(stages) if s.carry_episodes and s.world != "batched"]
    if carried:
        raise err(f"stages[{carried[0]}].carry_episodes", "episodes are carried "
                  "across iterations in world: batched only (Diagram workers restart "
                  "them)")  # fmt: skip
    if ppo.label_every and batched:
        raise err(f"stages[{batched[0]}].world", "online teacher labels "
                  "(ppo.label_every) need world: drake, the teacher plans in a Diagram "
                  "(batched is the default)")  # fmt: skip


def _generated(ld: FieldLoader, v: Any, f: str) -> GeneratedScenes:
    names = v.get("mix_presets") if isinstance(v, dict) else None
    if names is not None and (not isinstance(names, list) or not names):
        raise ld.err(f"{f}.mix_presets", "expected a non-empty list of presets")
    mixed = tuple(ld.string(n, f"{f}.mix_presets[{i}]", tuple(sorted(PRESETS)))
                  for i, n in enumerate(names or []))  # fmt: skip
    g = load_section(ld, GeneratedScenes, v, f, skip=frozenset({"mix_presets"}),
                     extra={"mix_presets": mixed})  # fmt: skip
    if g.mix_preset and g.mix_presets:
        raise ld.err(f"{f}.mix_presets", "set mix_preset or mix_presets, not both")
    if g.mix_share > 0.0 and not (g.mix_preset or g.mix_presets):
        raise ld.err(f"{f}.mix_share", "must be in [0, 1], with a mix_preset when > 0")
    if g.seed + g.count > VALIDATION_SEED:
        raise ld.err(f"{f}.seed", f"training seeds must stay below {VALIDATION_SEED} "
                     "(the validation suite's)")  # fmt: skip
    return g


def config_from_dict(d: dict) -> TrainConfig:
    """Rebuild a config stored in a checkpoint (plain data) without re-reading any file. Stored
    before 2026-12-20, the ``network`` fields were ``ppo.critic`` and ``ppo.turn_modes``; a
    stage stored without ``world`` ran in the Diagram (the default until 2026-12-21)."""
    if any("world" not in s for s in d.get("stages", [])):
        d = {**d, "stages": [{"world": "drake", **s} for s in d["stages"]]}
    if "network" not in d:
        ppo = dict(d.get("ppo", {}))
        net = {k: ppo.pop(k) for k in ("critic", "turn_modes") if k in ppo}
        d = {**d, "ppo": ppo, "network": net}
    return from_plain(TrainConfig, d)
