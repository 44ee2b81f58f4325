"""The compiled crowd step (crowdsteer/world/crowd_kernel.py), which the Diagram's Pedestrians
and the batched world step with, against the numpy reference (crowdsteer.world.crowd)."""

from __future__ import annotations

import numpy as np
import pytest

from crowdsteer.batched.env import BatchedCore, BatchedEnvConfig
from crowdsteer.batched.world import scene_walls
from crowdsteer.world.crowd import END_LOOP, END_STOP, PedestrianPlan, pedestrian_step
from crowdsteer.world.crowd_kernel import force_constants, pedestrian_step_compiled
from crowdsteer.world.kinematics import go_to_goal
from crowdsteer.world.social_force import SocialForceParams


def _random_world(rng: np.random.Generator, b: int = 6, n: int = 9, k: int = 4):
    """Walkers packed into a 4 x 4 m room (contacts, groups, loops, late starts, standing people,
    robot-aware ones), rotated boxes and pillars in it, two robots among them."""
    state = np.zeros((b, n, 6))
    state[..., :2] = rng.uniform(-2, 2, (b, n, 2))
    state[..., 2:4] = rng.normal(0, 0.6, (b, n, 2)) * (rng.random((b, n, 1)) < 0.7)
    state[..., 4] = rng.uniform(-np.pi, np.pi, (b, n))
    state[..., 5] = rng.integers(0, k, (b, n))
    plan = PedestrianPlan(
        start=state[..., :2].copy(),
        routes=rng.uniform(-3, 3, (b, n, k, 2)),
        route_len=rng.integers(0, k + 1, (b, n)),
        speed=rng.uniform(0.0, 1.6, (b, n)),
        robot_aware=rng.random((b, n)) < 0.5,
        group=rng.integers(-1, 3, (b, n)),
        end_mode=np.where(rng.random((b, n)) < 0.5, END_LOOP, END_STOP),
        start_time_s=rng.uniform(0, 2, (b, n)),
    )
    rects = np.concatenate(
        [rng.uniform(-2, 2, (b, 3, 2)), rng.uniform(-np.pi, np.pi, (b, 3, 1)),
         rng.uniform(0.05, 0.6, (b, 3, 2))], axis=-1,
    )  # fmt: skip
    circles = np.concatenate([rng.uniform(-2, 2, (b, 2, 2)), rng.uniform(0.05, 0.4, (b, 2, 1))], -1)
    robots = rng.uniform(-2, 2, (b, 2, 2))
    # The batched world's padding: a parked walker and a zero-size wall 10 km away.
    state[:, -1, :2] = plan.start[:, -1] = 1.0e4
    rects[:, -1] = [1.0e4, 1.0e4, 0.0, 0.0, 0.0]
    return state, plan, rng.uniform(0, 3, b), (rects, circles), robots


@pytest.mark.parametrize("seed", range(8))
def test_equals_the_numpy_step_on_random_crowds(seed):
    rng = np.random.default_rng(seed)
    state, plan, t, walls, robots = _random_world(rng)
    p = SocialForceParams()
    for substeps in (1, 3):
        want = pedestrian_step(state, plan, t, walls, robots, 0.1, p, substeps=substeps)
        got = pedestrian_step_compiled(state, plan, t, walls, robots, 0.1, p, substeps=substeps)
        np.testing.assert_allclose(got, want, rtol=0, atol=1e-9)
    # The random worlds exercise what the kernel branches on.
    moved = np.abs(want[..., :2] - state[..., :2]).max(axis=-1)
    assert (moved > 1e-3).mean() > 0.5 and (moved == 0).any()
    assert (want[..., 5] != state[..., 5]).any()


def test_other_constants_and_no_robots():
    rng = np.random.default_rng(11)
    state, plan, t, walls, _ = _random_world(rng)
    p = SocialForceParams(robot_evasion_gain=0.0, radius_m=0.3, group_spacing_m=0.4)
    none = np.zeros((state.shape[0], 0, 2))
    for robots in (none, rng.uniform(-2, 2, (state.shape[0], 1, 2))):
        want = pedestrian_step(state, plan, t, walls, robots, 0.1, p, reach_m=0.6)
        got = pedestrian_step_compiled(state, plan, t, walls, robots, 0.1, p, reach_m=0.6)
        np.testing.assert_allclose(got, want, rtol=0, atol=1e-9)


def test_the_constants_follow_the_parameters():
    p = SocialForceParams()
    c = force_constants(p)
    assert c[0] == p.tau_s and c[1] == p.radius_m and c[-1] == p.group_strength
    assert len(c) == 14


def test_no_walkers_is_a_copy():
    state = np.zeros((3, 0, 6))
    plan = PedestrianPlan(np.zeros((3, 0, 2)), np.zeros((3, 0, 1, 2)), np.zeros((3, 0), int),
                          np.zeros((3, 0)), np.zeros((3, 0), bool))  # fmt: skip
    walls = (np.zeros((3, 1, 5)), np.zeros((3, 0, 3)))
    out = pedestrian_step_compiled(state, plan, np.zeros(3), walls, np.zeros((3, 1, 2)), 0.1,
                                  SocialForceParams())  # fmt: skip
    assert out.shape == state.shape and out is not state


def test_one_world_and_several_leading_axes():
    # The Diagram's Pedestrians passes one world (no batch axis), shared walls and a float time.
    rng = np.random.default_rng(5)
    state, plan, t, walls, robots = _random_world(rng, b=1)
    one = PedestrianPlan(*(getattr(plan, f)[0] for f in (
        "start", "routes", "route_len", "speed", "robot_aware", "group", "end_mode",
        "start_time_s")))  # fmt: skip
    w1 = (walls[0][0], walls[1][0])
    p = SocialForceParams()
    want = pedestrian_step(state[0], one, float(t[0]), w1, robots[0], 0.1, p)
    got = pedestrian_step_compiled(state[0], one, float(t[0]), w1, robots[0], 0.1, p)
    assert got.shape == want.shape
    np.testing.assert_allclose(got, want, rtol=0, atol=1e-9)
    # A (2, 3) batch sharing one map: walls without leading axes broadcast.
    state, plan, t, walls, robots = _random_world(rng, b=6)
    grid = PedestrianPlan(*(getattr(plan, f).reshape(2, 3, *getattr(plan, f).shape[1:]) for f in (
        "start", "routes", "route_len", "speed", "robot_aware", "group", "end_mode",
        "start_time_s")))  # fmt: skip
    args = (state.reshape(2, 3, *state.shape[1:]), grid, t.reshape(2, 3), w1,
            robots.reshape(2, 3, 2, 2), 0.1, p)  # fmt: skip
    np.testing.assert_allclose(
        pedestrian_step_compiled(*args), pedestrian_step(*args), rtol=0, atol=1e-9
    )


@pytest.mark.parametrize("name", ["dense-ped", "narrow-ped", "val-dense-0"])
def test_every_tick_of_thirty_seconds_of_a_scene(name):
    # The batched world's step (the kernel inside) against the numpy step from the same state,
    # every tick of 30 s of a scene's episodes: equal to rounding. (Run free, the two drift apart:
    # a dense crowd amplifies rounding to metres in ~30 s, which is why the Diagram's Pedestrians
    # steps with the kernel too.)
    core = BatchedCore(BatchedEnvConfig((name,), 8))
    m, st = core.model, core.state
    core.reset(np.arange(8), 40 + np.arange(8))
    worst = 0.0
    for _ in range(300):
        walls = scene_walls(m, st.scene)
        xy = st.robots[..., :2].copy()
        want = pedestrian_step(st.walkers, st.plan, st.t, walls, xy, m.dt, m.crowd)
        core.step(go_to_goal(st.robots, st.current_target, core.limits), observe=False)
        worst = max(worst, float(np.abs(st.walkers - want).max()))
    assert worst <= 1e-9, worst
    assert np.abs(st.walkers[..., 2:4]).max() > 0.3  # the crowd walked
