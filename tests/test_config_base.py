"""Training configs built on another (``base:``): what merges, what replaces, which file an
error names, and ``crowdsteer train --show-config``'s output loading back to the same config."""

from __future__ import annotations

from pathlib import Path

import pytest
import yaml

from crowdsteer import cli
from crowdsteer.learn.config_base import merge_over, origin_of
from crowdsteer.learn.train_config import ConfigError, load_train_config

BASE = """\
method: lidar
seed: 3
workers: 0
backend: serial
ppo: {objective: kl, epochs: 2, minibatch: 64, lr: 0.0003}
reward: {collision_dist_m: 0.24}
stages:
  - {name: empty, scenarios: [empty], iterations: 2, steps_per_iteration: 128, world: drake}
"""


def _write(folder: Path, name: str, text: str) -> Path:
    p = folder / name
    p.write_text(text)
    return p


def _settings(cfg) -> dict:
    d = cfg.to_dict()
    d.pop("source")
    return d


def test_a_child_changes_only_what_it_names(tmp_path):
    _write(tmp_path, "base.yaml", BASE)
    child = _write(tmp_path, "child.yaml", "base: base.yaml\nseed: 4\nppo: {lr: 0.0001}\n")
    full = _write(tmp_path, "full.yaml", BASE.replace("seed: 3", "seed: 4").replace(
        "lr: 0.0003", "lr: 0.0001"))  # fmt: skip
    got = load_train_config(child)
    assert got.seed == 4 and got.ppo.lr == 0.0001
    assert got.ppo.epochs == 2 and got.ppo.minibatch == 64  # the base's other PPO fields stay
    assert got.source == str(child)
    assert _settings(got) == _settings(load_train_config(full))


def test_a_list_replaces_the_bases_whole(tmp_path):
    _write(tmp_path, "base.yaml", BASE)
    stage = "{name: static, scenarios: [train-static], iterations: 1, steps_per_iteration: 64}"
    child = _write(tmp_path, "child.yaml", f"base: base.yaml\nstages:\n  - {stage}\n")
    stages = load_train_config(child).stages
    assert [s.name for s in stages] == ["static"]
    assert stages[0].world == "batched"  # the field's default, not the base stage's "drake"


def test_bases_chain_and_a_shipped_name_resolves(tmp_path):
    _write(tmp_path, "mid.yaml", "base: smoke\nseed: 11\n")
    (tmp_path / "sub").mkdir()
    top = _write(tmp_path / "sub", "top.yaml", "base: ../mid.yaml\nppo: {lr: 0.001}\n")
    cfg = load_train_config(top)
    smoke = load_train_config("smoke")
    assert (cfg.seed, cfg.ppo.lr, cfg.ppo.epochs) == (11, 0.001, smoke.ppo.epochs)
    assert cfg.stages == smoke.stages


def test_a_cycle_of_bases_is_refused(tmp_path):
    _write(tmp_path, "a.yaml", "base: b.yaml\nseed: 1\n")
    _write(tmp_path, "b.yaml", "base: a.yaml\nseed: 2\n")
    with pytest.raises(ConfigError, match="cycle") as exc:
        load_train_config(tmp_path / "a.yaml")
    assert exc.value.field_path == "base"


@pytest.mark.parametrize(
    "base, reason",
    [("missing.yaml", "config file not found"),
     ("no-such-shipped", "no such config file or shipped config"),
     ("[1, 2]", "expected a config file name")],
)  # fmt: skip
def test_a_base_that_cannot_be_found_names_the_field(tmp_path, base, reason):
    child = _write(tmp_path, "child.yaml", f"base: {base}\nseed: 1\n")
    with pytest.raises(ConfigError, match=reason) as exc:
        load_train_config(child)
    assert (exc.value.field_path, exc.value.source) == ("base", str(child))


def test_an_error_names_the_file_that_wrote_the_field(tmp_path):
    base = _write(tmp_path, "base.yaml", BASE.replace("epochs: 2", "epochs: 0"))
    child = _write(tmp_path, "child.yaml", "base: base.yaml\nppo: {lr: 0.0001}\n")
    with pytest.raises(ConfigError) as exc:
        load_train_config(child)
    assert (exc.value.source, exc.value.field_path) == (str(base), "ppo.epochs")
    bad_child = _write(tmp_path, "bad.yaml", "base: base.yaml\nppo: {epochs: -1}\n")
    with pytest.raises(ConfigError) as exc:
        load_train_config(bad_child)
    assert (exc.value.source, exc.value.field_path) == (str(bad_child), "ppo.epochs")


def test_a_value_replacing_a_section_is_checked_as_the_section(tmp_path):
    _write(tmp_path, "base.yaml", BASE)
    child = _write(tmp_path, "child.yaml", "base: base.yaml\nppo: 5\n")
    with pytest.raises(ConfigError, match="expected a mapping") as exc:
        load_train_config(child)
    assert (exc.value.source, exc.value.field_path) == (str(child), "ppo")


def test_merge_over_records_origins_and_leaves_inputs_alone():
    base = {"a": {"x": 1, "y": {"z": 2}}, "b": [1, 2]}
    origins = {"a": "B", "a.x": "B", "a.y": "B", "a.y.z": "B", "b": "B"}
    out = merge_over(base, {"a": {"x": 5, "y": 7}, "b": [3]}, "T", origins)
    assert out == {"a": {"x": 5, "y": 7}, "b": [3]}
    assert base == {"a": {"x": 1, "y": {"z": 2}}, "b": [1, 2]}
    assert "a.y.z" not in origins  # replaced with its mapping
    find = origin_of(origins, "DEFAULT")
    assert (find("a.x"), find("a.y"), find("b[0].c"), find("c.d")) == ("T", "T", "T", "DEFAULT")


def test_show_config_prints_a_config_that_loads_back_the_same(tmp_path, capsys):
    _write(tmp_path, "base.yaml", BASE)
    child = _write(tmp_path, "child.yaml", "base: base.yaml\nppo: {lr: 0.0001}\n")
    assert cli.main(["train", "--config", str(child), "--show-config"]) == 0
    shown = capsys.readouterr().out
    assert shown.startswith(f"# {child}:")
    flat = _write(tmp_path, "flat.yaml", shown)
    assert "base" not in yaml.safe_load(shown)
    assert _settings(load_train_config(flat)) == _settings(load_train_config(child))
    assert not (tmp_path / "run").exists()
