"""Expert demonstrations and DAgger: who drives the robot, who labels the samples, and a DAgger
warm start that resumes exactly after a kill between rounds."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest
import torch

from crowdsteer.learn.checkpoint import load_checkpoint
from crowdsteer.learn.env import CrowdCore, EnvConfig
from crowdsteer.learn.imitation import demonstrate
from crowdsteer.learn.rollout import WorkerTask
from crowdsteer.learn.train import Trainer
from crowdsteer.learn.train_config import PretrainConfig, StageConfig, TrainConfig

KEYS = ("lidar", "goal", "velocity")


def _task(expert_prob: float, steps: int = 30) -> WorkerTask:
    return WorkerTask(-1, 0, steps, 3, 0.99, 0.95, kind="demo", action_noise=0.0,
                      expert_prob=expert_prob)  # fmt: skip


def _standing_learner(x: dict[str, torch.Tensor]) -> torch.Tensor:
    return torch.zeros(x["goal"].shape[0], 2)


@pytest.fixture(scope="module")
def core():
    return CrowdCore(EnvConfig(scenario="empty", depth=False))


def test_dagger_executes_the_learner_and_labels_with_the_expert(core):
    # The learner stands still: the robot never moves, yet every label is DWA's drive forward.
    out = demonstrate([core], KEYS, _task(0.0), _standing_learner)
    assert len(out["actions"]) == 30
    np.testing.assert_array_equal(out["obs"]["velocity"], 0.0)
    assert np.all(out["actions"][:, 0] > 0.0)
    # With the expert executing (pure demonstrations) the same labels make the robot move.
    expert = demonstrate([core], KEYS, _task(1.0))
    assert np.abs(expert["obs"]["velocity"][5:, 0]).min() > 0.05
    # A half mix moves, but not as far as the expert alone.
    mixed = demonstrate([core], KEYS, _task(0.5), _standing_learner)
    v_mixed, v_expert = mixed["obs"]["velocity"][:, 0], expert["obs"]["velocity"][:, 0]
    assert 0.0 < v_mixed.mean() < v_expert.mean()


def test_teacher_labels_come_from_the_privileged_planner():
    # A walker heads straight at the robot in the dense corridor: DWA (lidar) and the teacher
    # (the crowd's future) label the same states, and the teacher's run stays collision-free.
    core = CrowdCore(EnvConfig(scenario="dense-ped", depth=False, terminate_on_r_c=False))
    task = WorkerTask(-1, 0, 40, 3, 0.99, 0.95, kind="demo", action_noise=0.0, expert="teacher")
    out = demonstrate([core], KEYS, task)
    assert len(out["actions"]) == 40 and out["episodes"] == []  # still running: no collision
    dwa = demonstrate([core], KEYS, _task(1.0, 40))
    assert not np.allclose(out["actions"], dwa["actions"])
    # "mixed" hands scenes with walkers to the teacher: the same labels as "teacher" here.
    mixed = demonstrate([core], KEYS, replace(task, expert="mixed"))
    np.testing.assert_array_equal(mixed["actions"], out["actions"])


def test_mixed_expert_uses_the_teacher_only_where_there_are_walkers(core):
    # In the empty scene "mixed" is DWA: the same labels, sample for sample.
    mixed = WorkerTask(-1, 0, 20, 3, 0.99, 0.95, kind="demo", action_noise=0.0, expert="mixed")
    np.testing.assert_array_equal(
        demonstrate([core], KEYS, mixed)["actions"],
        demonstrate([core], KEYS, _task(1.0, 20))["actions"],
    )


def test_dagger_without_a_learner_is_refused(core):
    with pytest.raises(ValueError, match="needs the learner"):
        demonstrate([core], KEYS, _task(0.5))


def _dagger_config() -> TrainConfig:
    pre = PretrainConfig(steps=48, epochs=2, dagger_rounds=2, dagger_steps=32, dagger_epochs=2)
    return TrainConfig(
        method="lidar", stages=(StageConfig("a", ("empty",), 1, 48, world="drake"),),
        backend="serial", workers=0, checkpoint_every=1, pretrain=pre,
    )  # fmt: skip


def test_dagger_warm_start_resumes_exactly_after_a_kill(tmp_path, monkeypatch):
    straight = Trainer(_dagger_config(), tmp_path / "a", quiet=True)
    straight.run()
    info = straight.pretrain_info
    assert [info[k]["samples"] for k in ("bc", "dagger1", "dagger2")] == [48, 32, 32]
    assert [info[k]["expert_prob"] for k in ("bc", "dagger1", "dagger2")] == [1.0, 0.5, 0.25]
    assert straight.counters.pretrain_samples == 112
    assert not (tmp_path / "a" / "checkpoints" / "demos.pt").exists()  # only kept for bc_coef
    # The model card is written from the run's own records, DAgger rounds included.
    import crowdsteer.learn.modelcard as modelcard

    monkeypatch.setattr(modelcard, "models_dir", lambda: tmp_path)  # not the shipped models/
    pt, md = modelcard.package(tmp_path / "a", "dagger-test")
    card = md.read_text()
    rates = ", ".join(f"{info[f'dagger{r}']['goal_rate']:.2f}" for r in (1, 2))
    assert "(112 expert samples, 2 epochs" in card
    assert "then 2 DAgger rounds of 32 samples (expert share 0.5^round, 2 epochs each; " in card
    assert f"goal rate of the executed mix per round: {rates})" in card
    assert "- Stages: a ['empty'] x1" in card  # one PPO iteration ran after the warm start
    assert load_checkpoint(pt)["pretrain_info"] == info

    import crowdsteer.learn.imitation as imitation

    real, calls = imitation.behaviour_cloning, []

    def dies_in_round_two(*args, **kw):
        calls.append(1)
        if len(calls) == 3:
            raise KeyboardInterrupt  # the process dies during the second DAgger round
        return real(*args, **kw)

    monkeypatch.setattr(imitation, "behaviour_cloning", dies_in_round_two)
    with pytest.raises(KeyboardInterrupt):
        Trainer(_dagger_config(), tmp_path / "b", quiet=True).run()
    monkeypatch.setattr(imitation, "behaviour_cloning", real)
    resumed = Trainer(_dagger_config(), tmp_path / "b", resume=True, quiet=True)
    assert resumed.counters.dagger_round == 1 and not resumed.counters.pretrained
    resumed.run()
    assert resumed.counters.pretrain_samples == 112
    for k, v in straight.model.state_dict().items():
        assert torch.equal(v, resumed.model.state_dict()[k]), k
