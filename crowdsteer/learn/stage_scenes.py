"""The scenes of a training stage: the blocks of generated scenes a stage draws anew every
``generated.refresh_every`` iterations, and the scene that sizes the network."""

from __future__ import annotations

import tempfile
from pathlib import Path

from crowdsteer.learn.train_config import StageConfig, TrainConfig
from crowdsteer.world.procgen import PRESETS, generate
from crowdsteer.world.scenario import Scenario, load_scenario


def block_of(stage: StageConfig, stage_iteration: int) -> int:
    """The block of generated scenes in use at ``stage_iteration`` (0 when none refresh)."""
    g = stage.generated
    return stage_iteration // g.refresh_every if g and g.refresh_every else 0


def generated_scenes(out: Path, k: int, stage: StageConfig, stage_iteration: int) -> list[str]:
    """Scenario files of stage ``k``'s block of generated scenes at ``stage_iteration`` (written
    into ``OUT/scenes/stage{k}-block{b}/`` once; the same seeds always give the same files)."""
    g = stage.generated
    if g is None:
        return []
    folder = Path(out) / "scenes" / f"stage{k}-block{block_of(stage, stage_iteration)}"
    paths = []
    for preset, seed in g.scenes(stage_iteration):
        name = f"gen-{preset}-{seed}"
        path = folder / f"{name}.yaml"
        if not path.is_file():
            path = generate(seed, PRESETS[preset], name=name).write(folder)
        paths.append(str(path))
    return paths


def first_scenario(cfg: TrainConfig) -> Scenario:
    """The scene whose sensors and limits size the network: the first stage's first scenario,
    or its first generated scene."""
    stage = cfg.stages[0]
    if stage.scenarios:
        return load_scenario(stage.scenarios[0])
    g = stage.generated
    with tempfile.TemporaryDirectory() as tmp:
        return load_scenario(generate(g.seed, PRESETS[g.preset], name="first").write(tmp))
