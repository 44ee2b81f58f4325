"""The campaign's pieces: generated training scenes refreshed in blocks, validation during
training, resuming, and the run's records (compute hours, tables, model card)."""

from __future__ import annotations

import numpy as np
import pytest
import torch
from tests_helpers import straight_and_resumed

from crowdsteer.learn.checkpoint import load_checkpoint
from crowdsteer.learn.ppo import PPOConfig
from crowdsteer.learn.train_config import (
    ConfigError,
    GeneratedScenes,
    PretrainConfig,
    StageConfig,
    TrainConfig,
    ValidationConfig,
    load_train_config,
)


def test_generated_blocks_refresh_and_stay_off_the_validation_seeds(tmp_path):
    g = GeneratedScenes("train", count=3, seed=10, refresh_every=4)
    assert list(g.seeds(0)) == list(g.seeds(3)) == [10, 11, 12]
    assert list(g.seeds(4)) == [13, 14, 15]
    assert list(GeneratedScenes("train", 3, 10, 0).seeds(99)) == [10, 11, 12]
    mixed = GeneratedScenes("tight", 4, 10, 4, mix_preset="crowd", mix_share=0.25)
    assert mixed.scenes(4) == [("tight", 14), ("tight", 15), ("tight", 16), ("crowd", 17)]
    assert g.scenes(0) == [("train", 10), ("train", 11), ("train", 12)]
    several = GeneratedScenes("tight", 6, 0, 0, mix_share=0.5, mix_presets=("dense", "pinch"))
    assert [p for p, _ in several.scenes(0)] == ["tight"] * 3 + ["dense", "pinch", "dense"]
    cfg = tmp_path / "c.yaml"
    cfg.write_text("method: lidar\nstages:\n  - {name: g, iterations: 2, generated: {preset: "
                   "tight, count: 4, mix_share: 0.5, mix_presets: [dense, static]}}\n")  # fmt: skip
    assert load_train_config(cfg).stages[0].generated.mix_presets == ("dense", "static")
    cases = [
        ("stages:\n  - {name: g, iterations: 2, generated: {preset: train, count: 4, "
         "seed: 999998}}\n", r"stages\[0\]\.generated\.seed.*below 1000000"),
        ("stages:\n  - {name: g, iterations: 2, generated: {preset: nope}}\n",
         r"generated\.preset"),
        ("ppo: {label_every: 2}\nstages:\n  - {name: a, iterations: 1, scenarios: [empty]}\n",
         r"ppo\.label_every.*teacher"),
        ("validation: {scenarios: [val-nothing-*]}\nstages:\n  - {name: a, iterations: 1, "
         "scenarios: [empty]}\n", r"validation\.scenarios"),
        ("stages:\n  - {name: g, iterations: 2, generated: {preset: tight, mix_share: 0.3}}\n",
         r"generated\.mix_share.*mix_preset"),
        ("stages:\n  - {name: g, iterations: 2, generated: {preset: tight, mix_preset: nope, "
         "mix_share: 0.3}}\n", r"generated\.mix_preset"),
        ("stages:\n  - {name: g, iterations: 2, generated: {preset: tight, mix_presets: [dense, "
         "nope], mix_share: 0.3}}\n", r"generated\.mix_presets\[1\]"),
        ("stages:\n  - {name: g, iterations: 2, generated: {preset: tight, mix_presets: [], "
         "mix_share: 0.3}}\n", r"generated\.mix_presets: expected a non-empty list"),
        ("stages:\n  - {name: g, iterations: 2, generated: {preset: tight, mix_preset: crowd, "
         "mix_presets: [dense], mix_share: 0.3}}\n", r"generated\.mix_presets: .*not both"),
        ("validation: {average: 1.0}\nstages:\n  - {name: a, iterations: 1, "
         "scenarios: [empty]}\n", r"validation\.average.*\[0, 1\)"),
        # options no recipe used, removed 2026-12-20 (the teacher's own CLI keeps them)
        ("pretrain: {teacher_memory_s: 1}\nstages:\n  - {name: a, iterations: 1, "
         "scenarios: [empty]}\n", r"pretrain\.teacher_memory_s: unknown field"),
        ("pretrain: {teacher_pass_side_weight: -0.1}\nstages:\n  - {name: a, iterations: 1, "
         "scenarios: [empty]}\n", r"pretrain\.teacher_pass_side_weight.*\[0, 10\] m"),
        ("pretrain: {teacher_v_change_weight: 11}\nstages:\n  - {name: a, iterations: 1, "
         "scenarios: [empty]}\n", r"pretrain\.teacher_v_change_weight.*\[0, 10\] m"),
        ("pretrain: {teacher_wall_comfort_m: 0.1}\nstages:\n  - {name: a, iterations: 1, "
         "scenarios: [empty]}\n", r"pretrain\.teacher_wall_comfort_m: unknown field"),
        ("stages:\n  - {name: g, iterations: 2, generated: {preset: tight-far}}\n",
         r"generated\.preset.*tight-near"),
        ("ppo: {label_keyframe_weight: 1}\nstages:\n  - {name: a, iterations: 1, "
         "scenarios: [empty]}\n", r"ppo\.label_keyframe_weight: unknown field"),
        ("ppo: {advantage_coef: -1}\nstages:\n  - {name: a, iterations: 1, "
         "scenarios: [empty]}\n", r"ppo\.advantage_coef.*\[0, 10\]"),
        ("ppo: {label_near_walker_m: -1}\nstages:\n  - {name: a, iterations: 1, "
         "scenarios: [empty]}\n", r"ppo\.label_near_walker_m.*\[0, 20\] m"),
        ("pretrain: {expert: teacher}\nppo: {label_near_walker_m: 3}\nstages:\n  - {name: a, "
         "iterations: 1, scenarios: [empty]}\n", r"ppo\.label_near_walker_m.*label_every"),
    ]  # fmt: skip
    for body, match in cases:
        cfg.write_text("method: lidar\n" + body)
        with pytest.raises(ConfigError, match=match):
            load_train_config(cfg)
    c = load_train_config("crowdsteer-cpu-campaign")
    assert len(c.validation.scenarios) == 48 and c.stages[0].generated.count == 24


@pytest.mark.parametrize("average", [0.0, pytest.param(0.5, marks=pytest.mark.slow)])
def test_trainer_on_generated_blocks_with_validation_and_resume(tmp_path, monkeypatch, average):
    """Two blocks of generated scenes (a new pool at the block change), validation after
    iteration 2 keeping best.pt, and a resumed run that ends with the same weights (and the
    same weight average); with ``validation.average`` best.pt holds the averaged weights, and
    without it the run keeps its validated snapshot (``validation.keep_snapshots``)."""
    from crowdsteer.learn.train import Trainer

    weights = []  # the straight run's weights after each iteration (it runs first)
    iteration = Trainer.iteration

    def spy(self, pool, k):
        row = iteration(self, pool, k)
        weights.append({n: v.clone() for n, v in self.model.state_dict().items()})
        return row

    monkeypatch.setattr(Trainer, "iteration", spy)

    def cfg():
        return TrainConfig(
            method="lidar",
            stages=(StageConfig("g", (), 3, 48, GeneratedScenes("static", 2, 5, 2),
                                world="drake"),),
            backend="serial", workers=0, checkpoint_every=1, seed=4,
            ppo=PPOConfig(epochs=1, minibatch=48, label_every=2, label_coef=1.0,
                          bc_space="presquash", label_buffer=40),
            pretrain=PretrainConfig(expert="teacher"),
            validation=ValidationConfig(every=2, scenarios=("val-static-0",), episodes=1,
                                        average=average, keep_snapshots=not average),
        )  # fmt: skip

    straight = straight_and_resumed(cfg, tmp_path, stop_after=1)
    best = load_checkpoint(tmp_path / "a" / "checkpoints" / "best.pt")
    w1, w2 = weights[0], weights[1]
    for n, v in best["model"].items():
        # the average starts at the first update's weights: a2 = 0.5 * w1 + 0.5 * w2
        want = 0.5 * w1[n] + 0.5 * w2[n] if average and v.is_floating_point() else w2[n]
        assert torch.allclose(v, want, atol=1e-7), n
    assert ("model_current" in best) == bool(average)
    snap = tmp_path / "a" / "checkpoints" / "val-000002.pt"
    assert snap.is_file() == (not average)  # kept only where the config asks
    if not average:
        kept = load_checkpoint(snap)
        assert "optimizer" not in kept and kept["counters"]["iteration"] == 2
        assert all(torch.equal(kept["model"][n], v) for n, v in best["model"].items())
    assert (straight.state.average is not None) == bool(average)
    run = tmp_path / "a"
    assert sorted(p.name for p in (run / "scenes").iterdir()) == ["stage0-block0",
                                                                  "stage0-block1"]  # fmt: skip
    assert len(list((run / "scenes" / "stage0-block1").glob("*.yaml"))) == 2
    assert [r["iteration"] for r in straight.validation] == [2]
    assert (run / "checkpoints" / "best.pt").is_file() and (run / "validation.csv").is_file()
    assert all(r["labelled_frac"] > 0 for r in straight.history)
    assert [r["label_buffer"] for r in straight.history] == [24.0, 40.0, 40.0]  # ring of 40
    assert (run / "checkpoints" / "labels.pt").is_file()
    # The model card of the best validated checkpoint, from the run's own records.
    import crowdsteer.learn.modelcard as modelcard

    with pytest.MonkeyPatch.context() as mp:
        mp.setattr(modelcard, "models_dir", lambda: tmp_path)  # not the shipped models/
        pt, md = modelcard.package(run, "campaign-test", checkpoint="best.pt")
    card = md.read_text()
    assert "- Stages: g generated 'static' scenes, 2 per block from seed 5, a new block every " \
           "2 iterations x3" in card  # fmt: skip
    v = straight.validation[0]
    assert f"| **2** (this) | {v['env_steps']} | 1 | {v['success']:.3f} |" in card
    assert "- Accounted compute in all: " in card
    assert ("- Weights: moving average, decay 0.5" in card) == bool(average)
    assert load_checkpoint(pt)["validation"] == straight.validation


def test_model_card_accounts_for_dropped_branches(tmp_path):
    """A branch the run went back from keeps its records under branches/: its compute is summed
    from them (PPO rollout + update seconds, validation seconds) and named on the card."""
    from crowdsteer.learn.modelcard import _branch_lines, branch_compute

    assert branch_compute(tmp_path) == [] and _branch_lines(tmp_path, 1.0) == []
    b = tmp_path / "branches" / "labels-250-300"
    b.mkdir(parents=True)
    (b / "metrics.csv").write_text("iteration,rollout_s,update_s\n250,1800,900\n251,900,0\n")
    (b / "validation.csv").write_text("iteration,seconds,success\n275,1800,0.2\n")
    (tmp_path / "branches" / "no-validation").mkdir()
    ((tmp_path / "branches" / "no-validation") / "metrics.csv").write_text(
        "iteration,rollout_s,update_s\n7,3600,0\n"
    )
    assert branch_compute(tmp_path) == [("labels-250-300", 3600.0, 1800.0),
                                        ("no-validation", 3600.0, 0.0)]  # fmt: skip
    (line,) = _branch_lines(tmp_path, 2.0)
    assert "`labels-250-300` 1.50 h (PPO 1.00 h + validation 0.50 h)" in line
    assert line.endswith("With them the run's compute is 4.50 h")


def _small_generated_run(iterations: int, refresh_every: int, **kw) -> TrainConfig:
    """A serial ``lidar`` run of 48-step iterations on one generated ``static`` scene."""
    return TrainConfig(
        method="lidar",
        stages=(StageConfig("g", (), iterations, 48,
                            GeneratedScenes("static", 1, 5, refresh_every), world="drake"),),
        backend="serial", workers=0, checkpoint_every=5, seed=4,
        ppo=PPOConfig(epochs=1, minibatch=48), **kw,
    )  # fmt: skip


def test_a_run_stops_checkpointed_when_its_package_changes_on_disk(tmp_path, monkeypatch):
    """New workers import the package from disk at every block: a run whose sources changed
    since it started stops before the next pool, with its state saved, and says so."""
    import crowdsteer.learn.train as train_mod
    from crowdsteer.learn.run_records import SourceChangedError, source_digest

    pkg = tmp_path / "pkg"
    (pkg / "sub").mkdir(parents=True)
    (pkg / "a.py").write_text("x = 1\n")
    (pkg / "sub" / "b.py").write_text("y = 2\n")
    before = source_digest(pkg)
    assert source_digest(pkg) == before
    (pkg / "sub" / "b.py").write_text("y = 3\n")
    assert source_digest(pkg) != before

    digests = iter(["start", "start", "edited"])  # run start, block 0, block 1
    monkeypatch.setattr(train_mod, "source_digest", lambda: next(digests))
    cfg = _small_generated_run(3, refresh_every=1)
    trainer = train_mod.Trainer(cfg, tmp_path / "run", quiet=True)
    with pytest.raises(SourceChangedError, match=r"changed on disk.*iteration 1 \(checkpointed\)"):
        trainer.run()
    saved = load_checkpoint(tmp_path / "run" / "checkpoints" / "latest.pt")
    assert saved["counters"]["iteration"] == 1


def test_validation_checks_the_source_and_a_resumed_run_makes_up_a_missed_one(
    tmp_path, monkeypatch
):
    """Validation's evaluation spawns workers too: a changed package stops the run before it,
    checkpointed; the resumed run (new code) validates that iteration first, then goes on."""
    import crowdsteer.learn.train as train_mod
    from crowdsteer.learn.run_records import SourceChangedError

    digests = iter(["start", "start", "edited"])  # run start, block 0, validation at 1
    monkeypatch.setattr(train_mod, "source_digest", lambda: next(digests))
    cfg = _small_generated_run(
        2, refresh_every=0,
        validation=ValidationConfig(every=1, scenarios=("val-static-0",), episodes=1),
    )  # fmt: skip
    run = tmp_path / "run"
    with pytest.raises(SourceChangedError, match=r"validation's workers.*iteration 1 "):
        train_mod.Trainer(cfg, run, quiet=True).run()
    saved = load_checkpoint(run / "checkpoints" / "latest.pt")
    assert saved["counters"]["iteration"] == 1 and saved["validation"] == []
    monkeypatch.setattr(train_mod, "source_digest", lambda: "edited")
    resumed = train_mod.Trainer(cfg, run, resume=True, quiet=True)
    assert resumed.validator.pending(resumed.counters.iteration, resumed.validation)
    resumed.run()
    assert [r["iteration"] for r in resumed.validation] == [1, 2]
    assert not resumed.validator.pending(resumed.counters.iteration, resumed.validation)


def test_label_buffer_is_a_ring_that_survives_a_checkpoint():
    from crowdsteer.learn.imitation import LabelBuffer

    def batch(start, n):
        x = torch.arange(start, start + n, dtype=torch.float32)
        obs = {"depth": x.view(-1, 1, 1, 1).repeat(1, 3, 4, 5).to(torch.uint8),
               "goal": x.view(-1, 1).repeat(1, 2)}  # fmt: skip
        return obs, x.view(-1, 1).repeat(1, 2)

    buf = LabelBuffer(5)
    buf.add(*batch(0, 3))
    assert len(buf) == 3 and buf.view()[1][:, 0].tolist() == [0, 1, 2]
    buf.add(*batch(3, 4))  # 3, 4 fill the ring; 5, 6 overwrite the oldest (0, 1)
    assert len(buf) == 5 and sorted(buf.view()[1][:, 0].tolist()) == [2, 3, 4, 5, 6]
    assert buf.view()[0]["depth"].is_contiguous(memory_format=torch.channels_last)
    again = LabelBuffer.from_state(buf.state(), 5)
    again.add(*batch(7, 1))
    buf.add(*batch(7, 1))
    assert torch.equal(again.view()[1], buf.view()[1])
    assert torch.equal(again.view()[0]["depth"], buf.view()[0]["depth"])


def test_best_validation_compares_only_rows_over_the_same_scenes_and_episodes():
    from crowdsteer.learn.validation import best_validation

    old = [{"success": 0.44, "success/val-static": 1.0, "success/val-dense": 0.1},
           {"success": 0.30, "success/val-static": 0.5, "success/val-dense": 0.1}]  # fmt: skip
    grown = {"success": 0.35, "success/val-static": 1.0, "success/val-dense": 0.1,
             "success/val-chicane": 0.0}  # fmt: skip
    assert best_validation(old, grown) == -1.0  # the first row of a grown suite is its best
    assert best_validation([*old, grown], {**grown, "success": 0.2}) == 0.35
    assert best_validation(old, old[1]) == 0.44
    more = [{**r, "episodes": 8} for r in old]  # 8 seeds per scene: not compared with 4
    assert best_validation([*more[:1], {**old[0], "episodes": 4}], more[1]) == 0.44
    assert best_validation([{**old[0], "episodes": 4}], more[1]) == -1.0


def test_compute_hours_accumulate_rollout_and_update_time():
    from crowdsteer.learn.run_records import compute_hours

    rows = [{"iteration": i, "rollout_s": 1800.0, "update_s": 0.0} for i in range(3)]
    its, hours = compute_hours(rows)
    assert list(its) == [0, 1, 2] and np.allclose(hours, [0.5, 1.0, 1.5])
    assert compute_hours(rows[:1]) is None and compute_hours([{"iteration": 0}] * 3) is None


def test_hours_axis_is_invertible_past_the_run():
    from crowdsteer.learn.run_records import hours_axis

    its = np.array([0.0, 1.0, 2.0, 3.0])
    hours = np.array([1.0, 2.0, 4.0, 5.0])  # uneven: the middle iteration took twice as long
    fwd, inv = hours_axis(its, hours)
    x = np.array([-5.0, 0.0, 1.5, 3.0, 7.0])  # margins on both sides, as matplotlib plots them
    assert np.allclose(fwd(x), [1.0 - 5 * 4 / 3, 1.0, 3.0, 5.0, 5.0 + 4 * 4 / 3])  # mean rate 4/3 h
    assert np.allclose(inv(fwd(x)), x)


def test_hour_ticks_stay_inside_the_run():
    from crowdsteer.learn.run_records import hour_ticks

    # 31.4 h: the default locator would add 35, past the run's measured clock
    ticks = hour_ticks(31.4)
    assert ticks[0] == 0.0 and ticks[-1] == 30.0 and len(ticks) <= 8
    assert ticks == sorted(set(ticks))
    assert hour_ticks(0.4)[-1] <= 0.4 and len(hour_ticks(0.4)) >= 2


def test_weight_average_blends_floats_and_copies_the_rest():
    from crowdsteer.learn.averaging import update_average

    a = {"w": torch.tensor([1.0, 3.0]), "n": torch.tensor(2)}
    b = {"w": torch.tensor([3.0, 7.0]), "n": torch.tensor(5)}
    first = update_average(None, a, 0.75)
    assert torch.equal(first["w"], a["w"]) and first["w"] is not a["w"]
    avg = update_average(first, b, 0.75)
    assert torch.allclose(avg["w"], torch.tensor([1.5, 4.0]))  # 0.75 * a + 0.25 * b
    assert avg["n"].item() == 5 and torch.equal(first["w"], a["w"])  # inputs untouched
    with pytest.raises(ValueError, match="decay"):
        update_average(first, b, 1.0)
    with pytest.raises(ValueError, match="w: average"):
        update_average({"w": torch.zeros(3), "n": torch.tensor(0)}, b, 0.5)


def test_mean_checkpoint_averages_runs_weights_and_rejects_another_network(tmp_path, capsys):
    from crowdsteer.learn.averaging import main
    from crowdsteer.learn.checkpoint import save_checkpoint

    def ckpt(name, w, it, method="lidar"):
        model = {"w": torch.tensor([w, 2 * w]), "steps": torch.tensor(it)}
        return save_checkpoint(
            tmp_path / name,
            {"method": method, "model": model, "optimizer": {}, "counters": {"iteration": it}},
        )

    a, b = ckpt("a.pt", 1.0, 10), ckpt("b.pt", 3.0, 20)
    assert main([str(tmp_path / "m.pt"), str(a), str(b)]) == 0
    m = load_checkpoint(tmp_path / "m.pt")
    assert torch.allclose(m["model"]["w"], torch.tensor([2.0, 4.0]))
    assert m["model"]["steps"].item() == 20 and "optimizer" not in m
    assert m["weights"] == "mean of the weights at iterations 10, 20"
    c = ckpt("c.pt", 1.0, 30, method="depth-cpu")
    assert main([str(tmp_path / "n.pt"), str(a), str(c)]) == 2
    assert "a.pt: is not a 'depth-cpu' checkpoint" in capsys.readouterr().err


def test_metrics_table_keeps_statistics_that_later_rows_add(tmp_path):
    """A resumed run that logs a new statistic: metrics.csv gets the column, earlier rows an
    empty cell."""
    import csv

    from crowdsteer.learn.run_records import write_tables

    base = {"stage": 0, "stage_name": "a", "env_steps": 10, "episodes": 1, "goal_rate": 0.0,
            "ep_return": 1.0, "rollout_s": 1.0, "update_s": 1.0}  # fmt: skip
    history = [{**base, "iteration": 0}, {**base, "iteration": 1, "label_reversal_agree": 0.4}]
    write_tables(tmp_path, history, [], "t")
    rows = list(csv.DictReader(open(tmp_path / "metrics.csv")))
    assert [r["label_reversal_agree"] for r in rows] == ["", "0.4"]


def test_the_model_card_command_runs_after_every_definition():
    """``python -m crowdsteer.learn.modelcard`` calls ``main()`` from its ``__main__`` block: a
    helper defined below that block is missing when the command runs (a NameError seen once)."""
    import inspect

    import crowdsteer.learn.modelcard as modelcard

    src = inspect.getsource(modelcard).rstrip()
    assert src.endswith('if __name__ == "__main__":\n    main()'), src[-200:]
