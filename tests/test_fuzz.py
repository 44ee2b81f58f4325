"""Property-based robustness: scenario files and trajectory files either load or fail with the
project's own error naming file, field and reason — never another exception."""

from __future__ import annotations

import numpy as np
import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from crowdsteer.world.scenario import ScenarioError, load_scenario, scenario_dir
from crowdsteer.world.trajectories import RecordedCrowdData, TrajectoryError

BASE = yaml.safe_load((scenario_dir() / "dense-ped.yaml").read_text())

scalars = st.one_of(
    st.none(), st.booleans(), st.integers(-10**12, 10**12),
    st.floats(allow_nan=True, allow_infinity=True), st.text(max_size=12),
)  # fmt: skip
values = st.recursive(
    scalars,
    lambda c: st.lists(c, max_size=4) | st.dictionaries(st.text(max_size=8), c, max_size=4),
    max_leaves=12,
)  # fmt: skip


def _paths(d, prefix=()):
    if isinstance(d, dict):
        for k, v in d.items():
            yield (*prefix, k)
            yield from _paths(v, (*prefix, k))
    elif isinstance(d, list):
        for i, v in enumerate(d):
            yield (*prefix, i)
            yield from _paths(v, (*prefix, i))


PATHS = list(_paths(BASE))


def _mutate(doc, path, value, delete):
    import copy

    doc = copy.deepcopy(doc)
    node = doc
    for p in path[:-1]:
        node = node[p]
    if delete and isinstance(node, dict):
        node.pop(path[-1], None)
    else:
        node[path[-1]] = value
    return doc


def _check(tmp_path, text: str) -> None:
    f = tmp_path / "fuzz.yaml"
    f.write_text(text)
    try:
        load_scenario(f)
    except ScenarioError as exc:
        assert str(exc).startswith(str(f)) and exc.reason
    # Anything else propagates and fails the test.


@settings(
    max_examples=150, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture]
)
@given(path=st.sampled_from(PATHS), value=values, delete=st.booleans())
def test_mutated_scenarios_load_or_fail_cleanly(tmp_path, path, value, delete):
    _check(tmp_path, yaml.safe_dump(_mutate(BASE, path, value, delete)))


@settings(
    max_examples=100, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture]
)
@given(text=st.text(max_size=300))
def test_random_text_scenarios_fail_cleanly(tmp_path, text):
    _check(tmp_path, text)


@settings(
    max_examples=60, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture]
)
@given(extra=st.dictionaries(st.text(min_size=1, max_size=10), values, min_size=1, max_size=3))
def test_extra_top_level_fields_are_rejected_or_known(tmp_path, extra):
    _check(tmp_path, yaml.safe_dump({**BASE, **extra}))


row = st.tuples(
    st.floats(allow_nan=True, allow_infinity=True), st.integers(-5, 50),
    st.floats(-1e6, 1e6) | st.just(float("nan")), st.floats(-1e6, 1e6) | st.just(float("nan")),
)  # fmt: skip


@settings(
    max_examples=120, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture]
)
@given(
    rows=st.lists(row, max_size=30), junk=st.sampled_from(["", "x y", "1 2 3", "#c", "1e999 1 2 3"])
)
def test_trajectory_files_load_or_fail_cleanly(tmp_path, rows, junk):
    f = tmp_path / "traj.txt"
    lines = [f"{fr} {pid} {x} {y}" for fr, pid, x, y in rows] + [junk]
    f.write_text("\n".join(lines))
    try:
        data = RecordedCrowdData.load(f, 0.4)
    except TrajectoryError as exc:
        assert str(f) in str(exc)
        return
    # It loaded: every appearance is a pedestrian id of the file with finite, time-ordered samples,
    # and sampling anywhere in the recording gives finite states.
    ids = {pid for _, pid, _, _ in rows}
    assert data.appearances and {a.ped_id for a in data.appearances} <= ids
    for a in data.appearances:
        assert np.all(np.isfinite(a.xy)) and np.all(np.diff(a.t) > 0)
    pos, vel, present = data.sample(0.5 * data.duration_s)
    assert np.all(np.isfinite(pos[present])) and np.all(np.isfinite(vel[present]))
