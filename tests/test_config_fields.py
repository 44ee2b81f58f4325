"""The typed section loader shared by scenario and training files: bounds, choices and checks
declared beside the field, and stored configs rebuilt from plain data."""

from dataclasses import MISSING, dataclass, field
from pathlib import Path

import pytest

from crowdsteer.learn.train_config import (
    CONFIG_DIR,
    ConfigError,
    config_from_dict,
    load_train_config,
)
from crowdsteer.world.config_fields import from_plain, load_section, spec
from crowdsteer.world.scenario import FieldLoader, ScenarioError


@dataclass(frozen=True)
class Inner:
    gain: float = spec(1.0, 0.0, 2.0, lo_open=True, unit="m")
    names: tuple[str, ...] = ()


@dataclass(frozen=True)
class Section:
    count: int = spec(MISSING, 0, 5)
    mode: str = spec("a", choices=("a", "b"))
    modes: int = spec(0, 0, 8, check=lambda n: "must not be 1" if n == 1 else None)
    share: float = spec(0.5, 0.0, 1.0, hi_open=True)
    limit: float | None = None
    free: float = 3.0
    on: bool = False
    inner: Inner = field(default_factory=Inner)


def _load(raw, **kw):
    return load_section(FieldLoader("f.yaml", Path(".")), Section, raw, "s", **kw)


def test_declared_fields_load_and_defaults_fill_in():
    s = _load({"count": 3, "mode": "b", "limit": None, "free": -2.5, "on": True})
    assert (s.count, s.mode, s.limit, s.free, s.on, s.share) == (3, "b", None, -2.5, True, 0.5)


@pytest.mark.parametrize(
    "raw, message",
    [
        ({"count": 6}, r"f.yaml: s.count: must be between 0 and 5, got 6"),
        ({"count": 1, "mode": "c"}, r"s.mode: must be one of a, b, got 'c'"),
        ({"count": 1, "modes": 1}, r"s.modes: must not be 1"),
        ({"count": 1, "share": 1.0}, r"s.share: must be in \[0, 1\), got 1"),
        ({"count": 1, "free": 2e6}, r"s.free: must be <= 1e\+06"),
        ({"count": 1, "on": 1}, r"s.on: expected true or false"),
        ({"count": 1.5}, r"s.count: expected an integer"),
        ({"count": 1, "colour": 2}, r"s.colour: unknown field \(allowed: .*count"),
        ({}, r"s.count: missing required field"),
    ],
)
def test_each_field_is_checked_against_its_declaration(raw, message):
    with pytest.raises(ScenarioError, match=message):
        _load(raw, required=frozenset({"count"}))


def test_open_lower_end_and_unit_in_the_message():
    ld = FieldLoader("f.yaml", Path("."))
    with pytest.raises(ScenarioError, match=r"i.gain: must be in \(0, 2\] m, got 0"):
        load_section(ld, Inner, {"gain": 0.0}, "i")


def test_from_plain_rebuilds_nested_sections_and_tuples():
    s = Section(count=2, inner=Inner(gain=1.5, names=("x", "y")))
    from dataclasses import asdict

    plain = asdict(s)
    plain["inner"]["names"] = list(plain["inner"]["names"])  # as YAML/JSON would store it
    assert from_plain(Section, plain) == s
    del plain["free"]  # a key older data lacks takes its default
    assert from_plain(Section, plain) == s


@pytest.mark.parametrize("path", sorted(CONFIG_DIR.glob("*.yaml")), ids=lambda p: p.stem)
def test_shipped_configs_survive_the_checkpoint_round_trip(path):
    cfg = load_train_config(path)
    assert config_from_dict(cfg.to_dict()) == cfg


def test_source_is_not_a_config_field(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("method: lidar\nsource: x\nstages: [{name: a, scenarios: [empty], "
                   "iterations: 1}]\n")  # fmt: skip
    with pytest.raises(ConfigError, match="bad.yaml: source: set by the loader"):
        load_train_config(bad)


def test_a_config_stored_before_the_network_section_reads_its_critic_there():
    from crowdsteer.learn.train_config import NetworkConfig

    cfg = load_train_config(CONFIG_DIR / "crowdsteer-cpu-campaign.yaml")
    old = cfg.to_dict()
    old["ppo"].update(old.pop("network"))  # as checkpoints stored it before 2026-12-20
    assert config_from_dict(old).network == NetworkConfig(critic="privileged", turn_modes=2)
    assert config_from_dict(old) == cfg


def test_a_one_sided_bound_reads_as_an_open_interval():
    @dataclass(frozen=True)
    class OneSided:
        rate: float = spec(1.0, lo=0.0, lo_open=True, unit="Hz")

    ld = FieldLoader("f.yaml", Path("."))
    with pytest.raises(ScenarioError, match=r"o.rate: must be in \(0, inf\) Hz, got -1"):
        load_section(ld, OneSided, {"rate": -1.0}, "o")
    assert load_section(ld, OneSided, {"rate": 1e9}, "o").rate == 1e9
