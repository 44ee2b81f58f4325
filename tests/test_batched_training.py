"""Training stages in the batched world: an iteration is a pure function of weights, seed and
iteration (as the Diagram workers' are), its samples are the PPO update's format, and a stage
with ``world: batched`` trains and resumes from a config file."""

from __future__ import annotations

import numpy as np
import pytest

from crowdsteer.learn.batched_rollout import BatchedPool
from crowdsteer.learn.env import EnvConfig
from crowdsteer.learn.samples import WorkerTask, merge_results
from crowdsteer.learn.train import Trainer
from crowdsteer.learn.train_config import ConfigError, load_train_config


def _pool(method: str, privileged: bool) -> BatchedPool:
    cfgs = [EnvConfig("train-static", privileged=privileged),
            EnvConfig("dense-ped", privileged=privileged)]  # fmt: skip
    return BatchedPool(cfgs, method, batch=4)


def test_an_iteration_is_a_pure_function_of_weights_seed_and_iteration():
    pool = _pool("crowdsteer-cpu", privileged=True)
    assert len(pool.cores) == 2  # two robots and one: two models
    weights = pool.model.state_dict()
    task = WorkerTask(3, 0, 300, 11, 0.99, 0.95)
    a, b = pool.run(weights, [task])[0], pool.run(weights, [task])[0]
    for k in ("actions", "log_probs", "advantages", "returns"):
        assert np.array_equal(a[k], b[k]), k
    for k in a["obs"]:
        assert np.array_equal(a["obs"][k], b["obs"][k]), k
    other = pool.run(weights, [WorkerTask(4, 0, 300, 11, 0.99, 0.95)])[0]
    assert not np.array_equal(a["actions"], other["actions"])
    batch = merge_results([a])
    assert len(batch) >= 300 and batch.obs["depth"].dtype.is_floating_point is False
    assert set(batch.obs) == {"lidar", "depth", "goal", "velocity", "privileged"}
    assert np.isfinite(a["advantages"]).all() and a["episodes"]


def test_labels_and_demonstrations_stay_in_the_drake_world():
    from crowdsteer.errors import InputError

    pool = _pool("lidar", privileged=False)
    with pytest.raises(InputError, match="world: drake"):
        pool.collect(WorkerTask(0, 0, 10, 0, 0.99, 0.95, label_every=3))
    with pytest.raises(InputError, match="PPO samples only"):
        pool.collect(WorkerTask(0, 0, 10, 0, 0.99, 0.95, kind="demo"))


def test_a_batched_stage_trains_and_resumes(tmp_path):
    cfg_file = tmp_path / "batched.yaml"
    cfg_file.write_text(
        "method: lidar\nseed: 3\ncheckpoint_every: 1\n"
        "ppo: {objective: clip, epochs: 1, minibatch: 128}\n"
        "stages:\n  - {name: s, scenarios: [empty, train-static], iterations: 3,"
        " steps_per_iteration: 256, world: batched, batch: 8}\n"
    )
    cfg = load_train_config(cfg_file)
    assert cfg.stages[0].world == "batched" and cfg.stages[0].batch == 8
    full = Trainer(cfg, tmp_path / "full", quiet=True)
    full.run()
    part = Trainer(cfg, tmp_path / "part", quiet=True)
    part.run(stop_after=1)
    resumed = Trainer(cfg, tmp_path / "part", resume=True, quiet=True)
    resumed.run()
    assert resumed.counters.iteration == full.counters.iteration == 3
    for k, v in full.model.state_dict().items():
        assert np.array_equal(v.numpy(), resumed.model.state_dict()[k].numpy()), k


def test_a_finished_run_goes_on_when_its_last_stage_gets_more_iterations(tmp_path):
    """Raising the last stage's iterations in the config extends a finished run: the resumed
    run trains the extra iterations from where it ended, as if it had been asked for them."""

    def cfg_file(name: str, iterations: int):
        f = tmp_path / name
        f.write_text(
            "method: lidar\nseed: 3\ncheckpoint_every: 1\n"
            "ppo: {objective: clip, epochs: 1, minibatch: 128}\n"
            f"stages:\n  - {{name: s, scenarios: [empty], iterations: {iterations},"
            " steps_per_iteration: 256, world: batched, batch: 8}\n"
        )
        return load_train_config(f)

    full = Trainer(cfg_file("three.yaml", 3), tmp_path / "full", quiet=True)
    full.run()
    Trainer(cfg_file("two.yaml", 2), tmp_path / "ext", quiet=True).run()
    same = Trainer(cfg_file("two.yaml", 2), tmp_path / "ext", resume=True, quiet=True)
    same.run()
    assert (same.counters.stage, same.counters.iteration) == (1, 2)  # finished: nothing ran
    longer = Trainer(cfg_file("three.yaml", 3), tmp_path / "ext", resume=True, quiet=True)
    assert (longer.counters.stage, longer.counters.stage_iteration) == (0, 2)
    (change,) = longer.config_changes  # recorded for the model card
    before, after = change["changes"]["stages"]
    assert change["iteration"] == 2 and (before[0]["iterations"], after[0]["iterations"]) == (2, 3)
    longer.run()
    assert longer.counters.iteration == full.counters.iteration == 3
    assert longer.counters.stage == 1
    for k, v in full.model.state_dict().items():
        assert np.array_equal(v.numpy(), longer.model.state_dict()[k].numpy()), k


def test_an_unknown_world_is_refused(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("method: lidar\nstages:\n  - {name: s, scenarios: [empty], iterations: 1,"
                   " world: gazebo}\n")  # fmt: skip
    with pytest.raises(ConfigError, match=r"stages\[0\]\.world"):
        load_train_config(bad)


def test_training_defaults_to_the_batched_world_and_old_runs_keep_the_diagram(tmp_path):
    from crowdsteer.learn.train_config import config_from_dict

    plain = tmp_path / "plain.yaml"
    plain.write_text("method: lidar\nstages:\n  - {name: s, scenarios: [empty], iterations: 1}\n")
    cfg = load_train_config(plain)
    assert cfg.stages[0].world == "batched"
    stored = cfg.to_dict()
    assert config_from_dict(stored).stages[0].world == "batched"
    # A run stored before stages named their world ran in the Diagram: resuming it must not
    # move it to the batched world.
    del stored["stages"][0]["world"]
    assert config_from_dict(stored).stages[0].world == "drake"
    labels = tmp_path / "labels.yaml"
    labels.write_text("method: lidar\npretrain: {expert: teacher}\nppo: {label_every: 4}\n"
                      "stages:\n  - {name: s, scenarios: [empty], iterations: 1}\n")  # fmt: skip
    with pytest.raises(ConfigError, match=r"stages\[0\]\.world: .*need world: drake"):
        load_train_config(labels)


def test_the_shipped_recipes_name_the_world_they_were_trained_in():
    """A shipped config reproduces its model: a change of the default world must not move it."""
    import yaml

    from crowdsteer.paths import PACKAGE_DIR

    for path in sorted((PACKAGE_DIR / "configs").glob("*.yaml")):
        raw = yaml.safe_load(path.read_text())
        for i, stage in enumerate(raw["stages"]):
            assert stage.get("world") in ("drake", "batched"), f"{path.name} stages[{i}]"


def test_a_run_resumed_with_a_log_std_floor_trains_above_it(tmp_path):
    def cfg_file(name: str, ppo: str):
        f = tmp_path / name
        f.write_text(
            f"method: lidar\nseed: 3\ncheckpoint_every: 1\nppo: {{{ppo}}}\n"
            "stages:\n  - {name: s, scenarios: [empty], iterations: 2,"
            " steps_per_iteration: 256, world: batched, batch: 8}\n"
        )
        return load_train_config(f)

    base = "objective: clip, epochs: 1, minibatch: 128"
    Trainer(cfg_file("a.yaml", base), tmp_path / "run", quiet=True).run(stop_after=1)
    floored = cfg_file("b.yaml", base + ", log_std_min: -0.5")
    resumed = Trainer(floored, tmp_path / "run", resume=True, quiet=True)
    assert resumed.model.log_std.max().item() < -0.5  # the stored policy is narrower
    assert resumed.config_changes[0]["changes"]["ppo.log_std_min"] == [None, -0.5]
    row = resumed.run()
    assert min(row["log_std_v"], row["log_std_w"]) >= -0.5
    with pytest.raises(ConfigError, match="log_std_min"):
        cfg_file("c.yaml", base + ", log_std_min: 3.0")
