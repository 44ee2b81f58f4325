"""Online teacher labels inside PPO's rollouts (DAgger inside PPO): which steps get a label."""

from __future__ import annotations

import numpy as np

from crowdsteer.learn.env import CrowdCore, EnvConfig
from crowdsteer.learn.networks import make_network
from crowdsteer.learn.rollout import RolloutWorker, WorkerTask
from crowdsteer.learn.teacher import TeacherConfig

LIMITS = np.array([1.0, 0.4]) + 1e-6  # turtlebot2 (v_max m/s, w_max rad/s)


def _task(steps: int, **kw) -> WorkerTask:
    return WorkerTask(0, 0, steps, 5, 0.99, 0.95, **kw)


def test_rollout_labels_every_kth_step_with_the_teacher():
    worker = RolloutWorker([EnvConfig("narrow-ped", lidar=True, depth=False)], "lidar")
    state = make_network("lidar").state_dict()
    out = worker.collect(state, _task(30, teacher=TeacherConfig(), label_every=3))
    finite = np.isfinite(out["expert"]).all(axis=1)
    assert out["expert"].shape == (30, 2)
    assert finite[::3].all() and not finite[1::3].any() and not finite[2::3].any()
    assert (np.abs(out["expert"][finite]) <= LIMITS).all()
    plain = worker.collect(state, _task(30))
    assert not np.isfinite(plain["expert"]).any()
    # labels do not change what the policy does: same samples with and without them
    assert np.array_equal(plain["actions"], out["actions"])


def test_walker_distances_are_the_nearest_walker_centres():
    core = CrowdCore(EnvConfig("narrow-ped", lidar=True, depth=False))
    core.reset(3)
    for _ in range(5):
        core.step(np.array([[0.8, 0.1]]))
    crowd = core.world.crowd
    ped = crowd.states(core.world._sub(crowd, core.ctx))[:, :2]
    robot = core.robot_states[0, :2]
    want = np.min(np.hypot(*(ped - robot).T))
    assert core.walker_distances() == np.array([want])
    assert 0.0 < want < 20.0
    empty = CrowdCore(EnvConfig("empty", lidar=True, depth=False))
    empty.reset(0)
    assert np.isinf(empty.walker_distances()).all()


def test_steps_near_a_walker_get_a_label_too():
    """Every 3rd step, plus exactly the other steps on which the core reported a walker within
    ``label_near_m`` (the core's own readings, recorded as the rollout asks for them)."""
    worker = RolloutWorker([EnvConfig("narrow-ped", lidar=True, depth=False)], "lidar")
    core = worker.cores[0]
    seen: list[float] = []
    real = core.walker_distances

    def recorded():
        d = real()
        seen.append(float(d[0]))
        return d

    core.walker_distances = recorded
    state = make_network("lidar").state_dict()
    steps, near = 45, 3.0
    out = worker.collect(state, _task(steps, teacher=TeacherConfig(), label_every=3,
                                      label_near_m=near))  # fmt: skip
    assert out["episodes"] == []  # one episode: samples in step order, steps counted from 0
    finite = np.isfinite(out["expert"]).all(axis=1)
    others = np.flatnonzero(np.arange(steps) % 3 != 0)
    assert finite[::3].all()
    assert len(seen) == len(others)  # asked once per step that is not a 3rd one
    assert np.array_equal(finite[others], np.array(seen) <= near)
    # the walkers start ~4 m away and come within 3 m: both kinds of step occur
    assert 0 < finite[others].sum() < len(others)
    assert (np.abs(out["expert"][finite]) <= LIMITS).all()
    # the labels on the every-3rd steps are those of the plain schedule
    core.walker_distances = real
    plain = worker.collect(state, _task(steps, teacher=TeacherConfig(), label_every=3))
    assert np.array_equal(plain["expert"][::3], out["expert"][::3])
    assert np.array_equal(plain["actions"], out["actions"])


def test_a_label_buffer_resized_on_resume_still_overwrites_its_oldest_first():
    import torch

    from crowdsteer.learn.imitation import LabelBuffer

    def labels(first: int, n: int):
        a = torch.arange(first, first + n, dtype=torch.float32)
        return {"lidar": a[:, None].repeat(1, 3)}, torch.stack([a, -a], dim=1)

    ring = LabelBuffer(4)
    ring.add(*labels(0, 6))  # a full ring: 4, 5, 2, 3 in its slots, the oldest (2) at pos 2
    for cap, then, kept in ((6, 3, [3, 4, 5, 6, 7, 8]), (3, 1, [4, 5, 6]), (4, 2, [4, 5, 6, 7])):
        grown = LabelBuffer.from_state(ring.state(), cap)
        grown.add(*labels(6, then))
        got = sorted(grown.view()[1][:, 0].tolist())
        assert got == kept, cap
        assert sorted(grown.view()[0]["lidar"][:, 0].tolist()) == kept
    part = LabelBuffer(10)
    part.add(*labels(0, 3))
    bigger = LabelBuffer.from_state(part.state(), 4)
    bigger.add(*labels(3, 2))
    assert sorted(bigger.view()[1][:, 0].tolist()) == [1, 2, 3, 4]


def test_a_label_buffer_takes_a_key_that_comes_in_late_and_marks_rows_without_it():
    import torch

    from crowdsteer.learn.imitation import LabelBuffer

    def labels(first: int, n: int, extra: bool):
        a = torch.arange(first, first + n, dtype=torch.float32)
        obs = {"goal": a[:, None].repeat(1, 2)}
        if extra:
            obs["privileged"] = -a[:, None].repeat(1, 3)
        return obs, torch.stack([a, -a], dim=1)

    buf = LabelBuffer(6)
    buf.add(*labels(0, 2, extra=False))  # a buffer saved before the key was kept
    buf = LabelBuffer.from_state(buf.state(), 6)
    buf.add(*labels(2, 2, extra=True))
    buf.add(*labels(4, 1, extra=False))  # samples that lack it again
    obs, act = buf.view()
    assert act[:, 0].tolist() == [0, 1, 2, 3, 4] and obs["goal"][:, 0].tolist() == [0, 1, 2, 3, 4]
    priv = obs["privileged"]
    assert torch.isnan(priv[[0, 1, 4]]).all() and priv[[2, 3], 0].tolist() == [-2.0, -3.0]
    again = LabelBuffer.from_state(buf.state(), 6)
    assert torch.equal(again.view()[0]["privileged"].isnan(), priv.isnan())
