"""Training configuration files (YAML): method, PPO settings, reward, and the curriculum stages.

Validated at load like scenario files: an error names the file, the field and the reason.
Shipped configs live in ``crowdsteer/configs/`` and can be named without a path.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass, field, fields
from pathlib import Path
from typing import Any

from crowdsteer.errors import read_yaml
from crowdsteer.learn.cloning import BC_SPACES
from crowdsteer.learn.networks import METHODS
from crowdsteer.learn.ppo import PPOConfig
from crowdsteer.world.reward import RewardConfig
from crowdsteer.world.scenario import FieldLoader, ScenarioError, expand_scenarios, resolve_scenario

CONFIG_DIR = Path(__file__).resolve().parent.parent / "configs"


class ConfigError(ScenarioError):
    """A training config that cannot be used: ``file: field: reason``."""


@dataclass(frozen=True)
class GeneratedScenes:
    """Procedurally generated training scenes (crowdsteer/world/procgen.py) for a stage: ``count``
    scenes of ``preset`` from generator seed ``seed`` on, replaced by the next ``count`` seeds
    every ``refresh_every`` iterations (0: never), so that a long stage keeps meeting new worlds.
    Seeds stay below ``procgen.VALIDATION_SEED`` (the validation suite's). ``mix_preset``: a
    second preset for the last ``round(count * mix_share)`` seeds of every block."""

    preset: str = "train"
    count: int = 16
    seed: int = 0
    refresh_every: int = 0
    mix_preset: str = ""
    mix_share: float = 0.0

    def seeds(self, stage_iteration: int) -> range:
        block = stage_iteration // self.refresh_every if self.refresh_every else 0
        first = self.seed + block * self.count
        return range(first, first + self.count)

    def scenes(self, stage_iteration: int) -> list[tuple[str, int]]:
        """(preset, generator seed) of each scene of the block in use at ``stage_iteration``."""
        seeds = self.seeds(stage_iteration)
        k = round(self.count * self.mix_share) if self.mix_preset else 0
        return [(self.preset if j < self.count - k else self.mix_preset, s)
                for j, s in enumerate(seeds)]  # fmt: skip


@dataclass(frozen=True)
class StageConfig:
    name: str
    scenarios: tuple[str, ...]  # episodes are drawn from these, one diagram each per worker
    iterations: int
    steps_per_iteration: int = 2048  # samples (robot-steps) per iteration, over all workers
    generated: GeneratedScenes | None = None  # drawn alongside ``scenarios``
    # Where the stage's rollouts run: "drake" (the Diagram, in ``workers`` processes) or
    # "batched" (crowdsteer/batched/: ``batch`` episodes stepped together in this process).
    # Validation and every evaluation stay in the Diagram either way.
    world: str = "drake"
    batch: int = 64


@dataclass(frozen=True)
class ValidationConfig:
    """Evaluation of the current policy on held-out scenes during training (model selection):
    every ``every`` iterations (0: never), ``episodes`` per scene from ``seed``; the best mean
    success so far is kept as ``checkpoints/best.pt``. ``average`` > 0: validation (and so
    ``best.pt``) evaluates an exponential moving average of the weights instead, updated after
    every iteration with this decay (0.97: the last ~33 iterations), which smooths the
    policy-to-policy jumps of PPO; training itself always uses the current weights."""

    every: int = 0
    scenarios: tuple[str, ...] = ("val-*",)
    episodes: int = 2
    seed: int = 7000
    average: float = 0.0


@dataclass(frozen=True)
class PretrainConfig:
    """Behaviour cloning of the DWA planner before PPO; ``steps: 0`` (default) disables it."""

    steps: int = 0
    epochs: int = 20
    lr: float = 1e-3
    minibatch: int = 256
    action_noise: float = 0.3
    scenarios: tuple[str, ...] = ()  # default: the first stage's
    # After cloning: the policy's log-std (units of the action limits) at the start of PPO, and
    # how many first PPO iterations fit only the critic (the cloned actor is left untouched).
    log_std: float = -1.0
    value_iterations: int = 0
    # DAgger (Ross et al. 2011) after the first cloning: each round drives the robots with the
    # cloned policy (the expert's action instead with probability dagger_beta**(round + 1)),
    # labels every visited state with the expert's action, and re-fits on all samples so far.
    dagger_rounds: int = 0
    dagger_steps: int = 8000  # samples per round
    dagger_epochs: int = 8  # cloning epochs over the aggregate after each round
    dagger_beta: float = 0.5
    # Who labels the samples: "dwa" (the DWA baseline, sensor-based), "teacher" (the
    # privileged space-time planner of crowdsteer/learn/teacher.py, which sees the crowd's plans) or
    # "mixed" (the teacher in scenes with pedestrians, DWA in the others).
    expert: str = "dwa"
    teacher_margin_m: float = 0.02  # the teacher's clearance kept to walkers (m)
    teacher_wall_margin_m: float = 0.01  # and to walls (m)
    teacher_wall_comfort_m: float = 0.0  # soft cost below this wall clearance (m, teacher.py)
    teacher_sensed_only: bool = False  # the teacher plans only against walkers the lidar sees now
    teacher_constant_velocity: bool = False  # and extrapolates them at their current velocity
    teacher_turn_change_weight: float = 0.0  # tie-break toward its current turn (teacher.py)
    teacher_v_change_weight: float = 0.0  # and toward its current speed (m per v_max)
    teacher_pass_side_weight: float = 0.0  # keep-right cost per body passed (m, teacher.py)
    teacher_memory_s: float = 0.0  # sensed-only: walkers seen within this many s still count
    teacher_depth_view: bool = False  # sensed-only: also walkers in the depth camera's view


@dataclass(frozen=True)
class TrainConfig:
    method: str
    stages: tuple[StageConfig, ...]
    seed: int = 0
    workers: int = 2
    backend: str = "local"
    checkpoint_every: int = 5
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


EXPERTS = ("dwa", "teacher", "mixed")
# integer fields for which 0 (off) is valid
_ZERO_OK = {
    "steps",  # pretrain.steps: 0 (the default) means no warm start
    "value_iterations",
    "dagger_rounds",
    "label_every",
    "refresh_every",
    "every",
    "seed",
    "label_buffer",
    "label_decay_from",
    "turn_modes",
}


def _flat(ld: FieldLoader, cls, v: Any, f: str):
    """A frozen dataclass of numbers, ints, bools and strings from a mapping (unknown keys fail)."""
    defaults = cls()
    v = ld.mapping(v, f, {x.name for x in fields(cls)})
    kw = {}
    for k, val in v.items():
        kind = type(getattr(defaults, k))
        if kind is bool:
            kw[k] = ld.boolean(val, f"{f}.{k}")
        elif kind is int:
            kw[k] = ld.integer(val, f"{f}.{k}", 0 if k in _ZERO_OK else 1, 10_000_000)
        elif kind is str:
            kw[k] = ld.string(val, f"{f}.{k}")
        else:
            kw[k] = ld.number(val, f"{f}.{k}", -1e6, 1e6)
    return cls(**kw)


def _scenario_names(ld: FieldLoader, src: str, names: Any, f: str) -> None:
    """Every entry of ``names`` (a list) names a shipped scenario or a scenario file."""
    if not isinstance(names, list):
        raise ConfigError(src, f, "expected a list of scenario names")
    for j, name in enumerate(names):
        ld.string(name, f"{f}[{j}]")
        try:
            resolve_scenario(name)
        except ScenarioError as exc:
            raise ConfigError(src, f"{f}[{j}]", exc.reason) from None


def load_train_config(name_or_path: str | Path, overrides: dict | None = None) -> TrainConfig:
    path = resolve_config(name_or_path)
    src = str(path)
    raw = read_yaml(path, ConfigError)
    if not isinstance(raw, dict):
        raise ConfigError(src, "", "the file must hold a mapping of fields")
    raw.update(overrides or {})
    ld = FieldLoader(src, path.parent)
    ld.err = lambda f, reason: ConfigError(src, f, reason)  # type: ignore[method-assign]
    allowed = {x.name for x in fields(TrainConfig)} - {"source"}
    raw = ld.mapping(raw, "", allowed, {"method", "stages"})
    method = ld.string(raw["method"], "method", METHODS)
    if not isinstance(raw["stages"], list) or not raw["stages"]:
        raise ConfigError(src, "stages", "expected a non-empty list of stages")
    stages = []
    for i, s in enumerate(raw["stages"]):
        f = f"stages[{i}]"
        s = ld.mapping(
            s, f,
            {"name", "scenarios", "iterations", "steps_per_iteration", "generated", "world",
             "batch"},
            {"name", "iterations"},
        )  # fmt: skip
        scen = s.get("scenarios", [])
        if isinstance(scen, str):
            scen = [scen]
        gen = None
        if "generated" in s:
            gen = _generated(ld, src, s["generated"], f"{f}.generated")
        if not scen and gen is None:
            raise ConfigError(src, f"{f}.scenarios", "expected a scenario name or a list of them "
                              "(or a 'generated' block)")  # fmt: skip
        _scenario_names(ld, src, scen, f"{f}.scenarios")
        stages.append(
            StageConfig(
                ld.string(s["name"], f"{f}.name"),
                tuple(scen),
                ld.integer(s["iterations"], f"{f}.iterations", 1, 1_000_000),
                ld.integer(
                    s.get("steps_per_iteration", 2048), f"{f}.steps_per_iteration", 1, 10**7
                ),
                gen,
                ld.string(s.get("world", "drake"), f"{f}.world", ("drake", "batched")),
                ld.integer(s.get("batch", 64), f"{f}.batch", 1, 4096),
            )
        )
    ppo = _flat(ld, PPOConfig, raw.get("ppo", {}), "ppo")
    if ppo.objective not in ("kl", "clip"):
        raise ConfigError(src, "ppo.objective", f"must be kl or clip, got {ppo.objective!r}")
    init = raw.get("init_checkpoint")
    pre_raw = ld.mapping(
        raw.get("pretrain", {}), "pretrain", {x.name for x in fields(PretrainConfig)}
    )
    pre_scen = pre_raw.pop("scenarios", [])
    _scenario_names(ld, src, pre_scen, "pretrain.scenarios")
    pre = _flat(ld, PretrainConfig, pre_raw, "pretrain")
    pre = PretrainConfig(**{**asdict(pre), "scenarios": tuple(pre_scen)})
    if pre.expert not in EXPERTS:
        raise ConfigError(src, "pretrain.expert", f"must be one of {EXPERTS}, got {pre.expert!r}")
    for f in ("teacher_margin_m", "teacher_wall_margin_m", "teacher_wall_comfort_m"):
        if not 0.0 <= getattr(pre, f) <= 1.0:
            raise ConfigError(src, f"pretrain.{f}", f"must be in [0, 1] m, got {getattr(pre, f)}")
    for f in ("teacher_turn_change_weight", "teacher_v_change_weight", "teacher_pass_side_weight"):
        if not 0.0 <= getattr(pre, f) <= 10.0:
            raise ConfigError(src, f"pretrain.{f}", f"must be in [0, 10] m, got {getattr(pre, f)}")
    if not 0.0 <= pre.teacher_memory_s <= 60.0:
        raise ConfigError(src, "pretrain.teacher_memory_s",
                          f"must be in [0, 60] s, got {pre.teacher_memory_s}")  # fmt: skip
    reward = _flat(ld, RewardConfig, raw.get("reward", {}), "reward")
    static_rc = reward.collision_dist_static_m
    if static_rc is not None and not 0.0 < static_rc <= 1.0:
        raise ConfigError(src, "reward.collision_dist_static_m",
                          f"must be in (0, 1] m, got {static_rc}")  # fmt: skip
    if not 0.0 <= pre.dagger_beta <= 1.0:
        raise ConfigError(src, "pretrain.dagger_beta", f"must be in [0, 1], got {pre.dagger_beta}")
    if ppo.critic not in ("sensors", "privileged"):
        raise ConfigError(src, "ppo.critic", f"must be sensors or privileged, got {ppo.critic!r}")
    if not 0.0 <= ppo.label_keyframe_weight <= 100.0:
        raise ConfigError(src, "ppo.label_keyframe_weight",
                          f"must be in [0, 100], got {ppo.label_keyframe_weight}")  # fmt: skip
    if not 0.0 < ppo.label_decay <= 1.0:
        raise ConfigError(src, "ppo.label_decay", f"must be in (0, 1], got {ppo.label_decay}")
    if not 0.0 <= ppo.advantage_coef <= 10.0:
        raise ConfigError(src, "ppo.advantage_coef",
                          f"must be in [0, 10], got {ppo.advantage_coef}")  # fmt: skip
    if not 0.0 <= ppo.label_near_walker_m <= 20.0:
        raise ConfigError(src, "ppo.label_near_walker_m",
                          f"must be in [0, 20] m, got {ppo.label_near_walker_m}")  # fmt: skip
    if ppo.label_near_walker_m and not ppo.label_every:
        raise ConfigError(src, "ppo.label_near_walker_m", "adds labels to the online ones: set "
                          "ppo.label_every too")  # fmt: skip
    if not 0.0 <= ppo.aux_walker_coef <= 100.0:
        raise ConfigError(src, "ppo.aux_walker_coef",
                          f"must be in [0, 100], got {ppo.aux_walker_coef}")  # fmt: skip
    if ppo.turn_modes == 1 or not 0 <= ppo.turn_modes <= 8:
        raise ConfigError(src, "ppo.turn_modes",
                          f"must be 0 (off) or 2-8, got {ppo.turn_modes}")  # fmt: skip
    if ppo.aux_walker_coef and (ppo.critic != "privileged" or not ppo.label_buffer):
        raise ConfigError(src, "ppo.aux_walker_coef", "its targets are the privileged vectors "
                          "a label buffer keeps: set ppo.critic: privileged and "
                          "ppo.label_buffer")  # fmt: skip
    if ppo.bc_space not in BC_SPACES:
        raise ConfigError(src, "ppo.bc_space", f"must be one of {BC_SPACES}, got {ppo.bc_space!r}")
    if ppo.label_every and pre.expert != "teacher":
        raise ConfigError(src, "ppo.label_every", "online labels come from the teacher: set "
                          "pretrain.expert: teacher")  # fmt: skip
    val_raw = ld.mapping(raw.get("validation", {}), "validation",
                         {x.name for x in fields(ValidationConfig)})  # fmt: skip
    val_scen = val_raw.pop("scenarios", ["val-*"])
    if isinstance(val_scen, str):
        val_scen = [val_scen]
    try:
        val_scen = expand_scenarios(list(val_scen))
    except ScenarioError as exc:
        raise ConfigError(src, "validation.scenarios", exc.reason) from None
    _scenario_names(ld, src, val_scen, "validation.scenarios")
    val = ValidationConfig(**{**asdict(_flat(ld, ValidationConfig, val_raw, "validation")),
                              "scenarios": tuple(val_scen)})  # fmt: skip
    if not 0.0 <= val.average < 1.0:
        raise ConfigError(src, "validation.average", f"must be in [0, 1), got {val.average}")
    if pre.dagger_rounds and not pre.steps:
        raise ConfigError(src, "pretrain.dagger_rounds", "needs pretrain.steps > 0 (DAgger "
                          "starts from a cloned policy)")  # fmt: skip
    return TrainConfig(
        method=method,
        stages=tuple(stages),
        seed=ld.integer(raw.get("seed", 0), "seed", 0, 2**31 - 1),
        workers=ld.integer(raw.get("workers", 2), "workers", 0, 1024),
        backend=ld.string(raw.get("backend", "local"), "backend", ("local", "serial", "ray")),
        checkpoint_every=ld.integer(raw.get("checkpoint_every", 5), "checkpoint_every", 1, 10**6),
        ppo=ppo,
        reward=reward,
        init_checkpoint=None if init is None else ld.string(init, "init_checkpoint"),
        pretrain=pre,
        validation=val,
        source=src,
    )


def _generated(ld: FieldLoader, src: str, v: Any, f: str) -> GeneratedScenes:
    from crowdsteer.world.procgen import PRESETS, VALIDATION_SEED

    g = _flat(ld, GeneratedScenes, v, f)
    if g.preset not in PRESETS:
        raise ConfigError(src, f"{f}.preset", f"must be one of {sorted(PRESETS)}, got {g.preset!r}")
    if g.mix_preset and g.mix_preset not in PRESETS:
        raise ConfigError(src, f"{f}.mix_preset",
                          f"must be one of {sorted(PRESETS)}, got {g.mix_preset!r}")  # fmt: skip
    if not 0.0 <= g.mix_share <= 1.0 or (g.mix_share > 0.0 and not g.mix_preset):
        raise ConfigError(src, f"{f}.mix_share", "must be in [0, 1], with a mix_preset when > 0")
    if g.seed + g.count > VALIDATION_SEED:
        raise ConfigError(src, f"{f}.seed", f"training seeds must stay below {VALIDATION_SEED} "
                          "(the validation suite's)")  # fmt: skip
    return g


def config_from_dict(d: dict) -> TrainConfig:
    """Rebuild a config stored in a checkpoint (plain data) without re-reading any file."""
    return TrainConfig(
        method=d["method"],
        stages=tuple(
            StageConfig(
                s["name"],
                tuple(s["scenarios"]),
                s["iterations"],
                s["steps_per_iteration"],
                GeneratedScenes(**s["generated"]) if s.get("generated") else None,
                s.get("world", "drake"),
                s.get("batch", 64),
            )
            for s in d["stages"]
        ),
        seed=d["seed"],
        workers=d["workers"],
        backend=d["backend"],
        checkpoint_every=d["checkpoint_every"],
        ppo=PPOConfig(**d["ppo"]),
        reward=RewardConfig(**d["reward"]),
        init_checkpoint=d.get("init_checkpoint"),
        pretrain=PretrainConfig(
            **{
                **d.get("pretrain", {}),
                "scenarios": tuple(d.get("pretrain", {}).get("scenarios", ())),
            }
        ),
        validation=ValidationConfig(
            **{
                **d.get("validation", {}),
                "scenarios": tuple(d.get("validation", {}).get("scenarios", ("val-*",))),
            }
        ),
        source=d.get("source", ""),
    )
