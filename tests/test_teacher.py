"""The privileged space-time teacher: its motion model, its maps, its search, a real scene."""

from __future__ import annotations

import numpy as np
import pytest
from crowdsteer.systems.diff_drive import diff_drive_step
from crowdsteer.systems.lidar import LidarConfig, scan

from crowdsteer.learn.env import CrowdCore, EnvConfig
from crowdsteer.learn.planner import (
    StaticField,
    TeacherConfig,
    _prune,
    plan_command,
    unicycle_rollout,
)
from crowdsteer.learn.teacher import Teacher, visible_walkers
from crowdsteer.world.robots import RobotLimits

LIM = RobotLimits()
BOX = np.array([[5.0, 0.0, 0.0, 0.1, 3.0]])  # one wall (x, y, yaw, half-x, half-y) across x = 5


def _wall_field(rects=BOX) -> StaticField:
    return StaticField(rects, np.zeros((0, 3)), (-2.0, 9.0, -4.5, 4.5), 0.177)


def test_rollout_matches_the_robot_base_within_a_centimetre():
    start = np.array([0.0, 0.0, 0.3, 0.2, 0.0])
    pts, end = unicycle_rollout(start[None], np.array([[0.8, -0.4]]), 30, 0.1, 1.0, 2.0)
    s = start.copy()
    for _ in range(30):
        s = diff_drive_step(s, np.array([0.8, -0.4]), LIM, 1.0, 2.0, 0.1)
    assert np.linalg.norm(end[0, :2] - s[:2]) < 0.01
    assert abs(end[0, 3] - s[3]) < 1e-9 and abs(end[0, 4] - s[4]) < 1e-9
    assert np.allclose(pts[0, -1], end[0, :2])


def _plain_rollout(start, cmd, steps, dt, accel, alpha, substeps=4):
    """The rollout as plain expressions, one new array per operation (the buffered one must
    reproduce it bit for bit)."""
    x, y, th, v, w = (start[:, k].copy() for k in range(5))
    out, h = np.empty((start.shape[0], steps, 2)), dt / substeps
    for k in range(steps):
        for _ in range(substeps):
            v = np.minimum(np.maximum(cmd[:, 0], v - accel * h), v + accel * h)
            w = np.minimum(np.maximum(cmd[:, 1], w - alpha * h), w + alpha * h)
            mid = (th + 0.5 * h * w).astype(np.float32)
            x = x + v * h * np.cos(mid)
            y = y + v * h * np.sin(mid)
            th = th + w * h
        out[:, k, 0], out[:, k, 1] = x, y
    return out, np.column_stack([x, y, th, v, w])


@pytest.mark.parametrize("steps", [1, 5, 20])
def test_rollout_is_bit_for_bit_the_plain_computation(steps):
    rng = np.random.default_rng(steps)
    m = 300
    start = np.column_stack(
        [rng.normal(size=(m, 3)), rng.uniform(0, 0.5, m), rng.uniform(-0.4, 0.4, m)]
    )
    cmd = np.column_stack([rng.choice([0.0, 0.25, 0.5], m), rng.choice([-0.4, 0.0, 0.4], m)])
    for accel, alpha in ((1.0, 2.0), (0.2, 0.3), (0.0, 2.0)):  # ramps that end early, late, never
        pts, end = unicycle_rollout(start, cmd, steps, 0.1, accel, alpha)
        ref_pts, ref_end = _plain_rollout(start, cmd, steps, 0.1, accel, alpha)
        assert np.array_equal(pts, ref_pts) and np.array_equal(end, ref_end)


def test_geodesic_distance_goes_around_a_wall():
    field = _wall_field()
    target = np.array([8.0, 0.0])
    d = field.distance(target, np.array([[2.0, 0.0], [8.0, 4.2], [7.0, 0.0]]))
    assert d[2] < 1.1  # open line of sight: about the straight distance
    straight = 6.0
    around = 2 * np.hypot(3.0, 3.0 + 0.177)  # past the wall's end at y = 3
    assert d[0] > straight + 1.0 and abs(d[0] - around) < 0.5
    assert np.isfinite(d[1])
    blocked = field.distance(target, np.array([[5.0, 0.0]]))  # inside the wall
    assert np.isinf(blocked[0])


def test_prune_keeps_the_best_of_every_group_besides_the_beam():
    cost = np.array([5.0, 1.0, 2.0, 9.0, 8.0, 3.0])
    group = np.array([0, 0, 0, 1, 1, 2])
    keep = _prune(cost, group, beam=2, per_group=1)
    assert list(keep) == [1, 2, 5, 4]  # the beam (1, 2) plus the best of groups 1 and 2


def test_open_floor_drives_straight_at_the_goal():
    field = StaticField(np.zeros((0, 5)), np.zeros((0, 3)), (-1.0, 9.0, -3.0, 3.0), 0.177)
    cmd, cost = plan_command(
        np.zeros(5), np.array([[8.0, 0.0]]), field, np.zeros((70, 0, 2)), np.zeros(0), LIM,
        1.0, 2.0, 0.1,
    )  # fmt: skip
    assert cmd[0] == LIM.v_max and cmd[1] == 0.0
    assert cost < 8.0 - 3.0  # free, and most of the way there within the 7 s horizon


def test_a_walker_head_on_makes_it_swerve_and_stay_clear():
    field = StaticField(np.zeros((0, 5)), np.zeros((0, 3)), (-1.0, 12.0, -4.0, 4.0), 0.177)
    t = 0.1 * np.arange(1, 71)
    walker = np.column_stack([6.0 - 1.2 * t, np.zeros_like(t)])[:, None, :]  # on the robot's line
    state = np.array([0.0, 0.0, 0.0, 0.5, 0.0])
    cmd, cost = plan_command(
        state, np.array([[10.0, 0.0]]), field, walker, np.array([0.25]), LIM, 1.0, 2.0, 0.1
    )
    assert cmd[1] != 0.0
    assert cost < 50.0  # a collision-free sequence exists (a hit costs at least 100)
    still, _ = plan_command(
        state, np.array([[10.0, 0.0]]), field, np.zeros((70, 0, 2)), np.zeros(0), LIM,
        1.0, 2.0, 0.1,
    )  # fmt: skip
    assert still[1] == 0.0  # without the walker it would not have turned


def test_pass_side_convention_decides_which_way_to_swerve():
    """A head-on walker a little off either side of the robot's line: without the convention the
    planner swerves away from its offset (the cheaper side); with a keep-right weight larger
    than the difference it passes the walker with the walker on its left in both cases, and
    the weight changes nothing without walkers."""
    field = StaticField(np.zeros((0, 5)), np.zeros((0, 3)), (-1.0, 12.0, -4.0, 4.0), 0.177)
    t = 0.1 * np.arange(1, 71)
    state = np.array([0.0, 0.0, 0.0, 0.5, 0.0])
    goal = np.array([[10.0, 0.0]])
    keep_right = TeacherConfig(pass_side_weight=1.0)

    def plan(offset: float, cfg: TeacherConfig) -> np.ndarray:
        walker = np.column_stack([6.0 - 1.2 * t, np.full_like(t, offset)])[:, None, :]
        cmd, _ = plan_command(state, goal, field, walker, np.array([0.25]), LIM, 1.0, 2.0, 0.1, cfg)
        return cmd

    assert plan(-0.1, TeacherConfig())[1] > 0.0  # walker slightly right: swerves left
    assert plan(0.1, TeacherConfig())[1] < 0.0
    assert plan(-0.1, keep_right)[1] < 0.0  # the convention: right of the walker in both
    assert plan(0.1, keep_right)[1] < 0.0
    _, free = plan_command(state, goal, field, np.zeros((70, 0, 2)), np.zeros(0), LIM, 1.0, 2.0,
                           0.1)  # fmt: skip
    _, free_kr = plan_command(state, goal, field, np.zeros((70, 0, 2)), np.zeros(0), LIM, 1.0,
                              2.0, 0.1, keep_right)  # fmt: skip
    assert free == free_kr


def test_v_change_weight_holds_the_speed_on_open_floor_and_is_off_at_zero():
    """Open floor at 0.5 m/s: the planner speeds up to v_max; a large cost on a first command's v
    away from the current one keeps 0.5 (the other levels are >= 0.25 m/s away); zero weight
    changes neither the command nor the cost."""
    field = StaticField(np.zeros((0, 5)), np.zeros((0, 3)), (-1.0, 12.0, -3.0, 3.0), 0.177)
    state, goal, none = np.array([0.0, 0.0, 0.0, 0.5, 0.0]), np.array([[10.0, 0.0]]), np.zeros(0)

    def plan(cfg: TeacherConfig):
        return plan_command(state, goal, field, np.zeros((70, 0, 2)), none, LIM, 1.0, 2.0, 0.1, cfg)

    assert plan(TeacherConfig())[0][0] == LIM.v_max
    assert plan(TeacherConfig(v_change_weight=5.0))[0][0] == 0.5
    (cmd, cost), (cmd0, cost0) = plan(TeacherConfig(v_change_weight=0.0)), plan(TeacherConfig())
    assert (cmd == cmd0).all() and cost == cost0


def test_wall_comfort_moves_a_path_off_a_wall_it_would_skim():
    """A wall along the robot's way 12 cm from its footprint: the hard margin alone lets it
    drive straight on, the soft wall cost below 25 cm steers it away; no cost at 0 m."""
    wall = np.array([[5.0, 0.35, 0.0, 6.0, 0.05]])  # face at y = 0.30
    field = StaticField(wall, np.zeros((0, 3)), (-2.0, 12.0, -3.0, 1.0), 0.177)
    state, goal, none = np.array([0.0, 0.0, 0.0, 0.5, 0.0]), np.array([[10.0, 0.0]]), np.zeros(0)

    def plan(cfg: TeacherConfig):
        return plan_command(state, goal, field, np.zeros((70, 0, 2)), none, LIM, 1.0, 2.0, 0.1, cfg)

    assert plan(TeacherConfig())[0][1] == 0.0
    assert plan(TeacherConfig(wall_comfort_m=0.25))[0][1] < 0.0  # turns right, off the wall
    (cmd, cost), (cmd0, cost0) = plan(TeacherConfig(wall_comfort_weight=5.0)), plan(TeacherConfig())
    assert (cmd == cmd0).all() and cost == cost0


def test_teacher_predicts_the_robot_blind_crowd_exactly_and_makes_progress():
    core = CrowdCore(EnvConfig(scenario="dense-ped", depth=False, terminate_on_r_c=False))
    teacher = Teacher(core)
    core.reset(1000)
    pred = teacher.predict_crowd()
    x0 = core.robot_states[0, 0]
    for k in range(25):
        _, _, _, _, infos = core.step(teacher.commands())
        ctx = core.world._sub(teacher.crowd, core.ctx)
        np.testing.assert_allclose(teacher.crowd.states(ctx)[:, :2], pred[k], atol=1e-9)
    assert infos[0]["outcome"] == "running"
    assert core.robot_states[0, 0] - x0 > 1.0


def test_visibility_follows_the_real_scan_range_field_of_view_and_occlusion():
    # Walkers (r = 0.25 m) seen from the origin facing +x, with the real ray caster's scan of
    # the walkers and one wall: ahead (seen), behind the wall (hidden), in the 120 deg blind
    # sector behind the robot (hidden), beyond 4 m (hidden), behind another walker (hidden).
    walkers = np.array([[2.0, 0.0], [0.0, 3.0], [-2.0, 0.0], [4.6, 1.0], [3.5, 0.0]])
    wall = np.array([[0.0, 2.0, 0.0, 1.0, 0.05]])  # across the way to walker 1
    circles = np.column_stack([walkers, np.full(len(walkers), 0.25)])
    cfg = LidarConfig()
    ranges = scan(np.zeros(2), 0.0, wall, circles, cfg)
    seen = visible_walkers(
        np.zeros(2), 0.0, ranges, walkers, 0.25, np.deg2rad(cfg.fov_deg), cfg.max_range_m
    )
    assert seen.tolist() == [True, False, False, False, False]
    # Turned to face it, the robot sees the walker that was in its blind sector.
    ranges = scan(np.zeros(2), np.pi, wall, circles, cfg)
    seen = visible_walkers(
        np.zeros(2), np.pi, ranges, walkers, 0.25, np.deg2rad(cfg.fov_deg), cfg.max_range_m
    )
    assert seen[2] and not seen[0]
    # The depth camera's view (60 deg, 5 m) adds the walker at 4.5 m ahead, whose bearing the
    # scan shows clear (no return), unless something nearer on that bearing hides it.
    ranges = scan(np.zeros(2), 0.0, wall, circles, cfg)
    view = (np.deg2rad(60.0), 5.0)
    seen = visible_walkers(np.zeros(2), 0.0, ranges, walkers, 0.25, np.deg2rad(cfg.fov_deg),
                           cfg.max_range_m, view=view)  # fmt: skip
    assert seen.tolist() == [True, False, False, True, False]
    post = np.array([[3.0, 0.65, 0.0, 0.05, 0.3]])  # on the bearing to walker 3
    ranges = scan(np.zeros(2), 0.0, np.vstack([wall, post]), circles, cfg)
    seen = visible_walkers(np.zeros(2), 0.0, ranges, walkers, 0.25, np.deg2rad(cfg.fov_deg),
                           cfg.max_range_m, view=view)  # fmt: skip
    assert seen.tolist() == [True, False, False, False, False]


def test_sensed_only_teacher_plans_against_the_walkers_its_lidar_sees():
    core = CrowdCore(EnvConfig(scenario="dense-ped", depth=False, terminate_on_r_c=False))
    full = Teacher(core)
    seen = Teacher(core, TeacherConfig(sensed_only=True))
    cv = Teacher(core, TeacherConfig(sensed_only=True, constant_velocity=True))
    core.reset(1000)
    steps = np.arange(1, full.horizon + 1)[:, None, None] * core.dt
    everyone = full._walkers_for(0, steps, full.predict_crowd())
    some = seen._walkers_for(0, steps, seen.predict_crowd())
    assert 0 < some.shape[1] < everyone.shape[1]  # 18 walkers in a 19 m corridor: not all in 4 m
    # The seen walkers' forecasts are the model's own; constant velocity starts the same way.
    matches = (np.abs(everyone[:, :, None] - some[:, None]).max(axis=(0, 3)) < 1e-12).any(axis=0)
    assert matches.all()
    straight = cv._walkers_for(0, steps, None)
    assert straight.shape == some.shape
    np.testing.assert_allclose(straight[0], some[0], atol=0.05)  # 1 step: ~13 cm walked
    command = seen.commands()
    assert command.shape == (1, 2) and 0.0 <= command[0, 0] <= core.limits.v_max


def test_teacher_memory_keeps_walkers_seen_within_its_window_and_forgets_a_new_episode():
    core = CrowdCore(EnvConfig(scenario="dense-ped", depth=False, terminate_on_r_c=False))
    t = Teacher(core, TeacherConfig(sensed_only=True, memory_s=0.25))
    core.reset(1000)
    n = t.crowd.count
    first = np.zeros(n, bool)
    first[[0, 3]] = True
    assert t._remembered(0, first).tolist() == first.tolist()
    none = np.zeros(n, bool)
    for k, kept in ((1, True), (2, True), (3, False)):  # 0.1 s steps: kept through 0.25 s only
        core.step(np.zeros((core.num_robots, 2)))
        mask = t._remembered(0, none)
        assert mask[[0, 3]].tolist() == [kept, kept] and mask.sum() == 2 * kept, k
    core.reset(1001)  # a new episode starts with an empty memory
    assert not t._remembered(0, none).any()
    # In planning: after a step, a remembering teacher plans against at least the walkers seen now.
    steps = np.arange(1, t.horizon + 1)[:, None, None] * core.dt
    plain = Teacher(core, TeacherConfig(sensed_only=True))
    t._walkers_for(0, steps, None)
    core.step(np.zeros((core.num_robots, 2)))
    assert t._walkers_for(0, steps, None).shape[1] >= plain._walkers_for(0, steps, None).shape[1]


def test_reused_forecast_equals_a_fresh_one(monkeypatch):
    import crowdsteer.world.crowd_kernel as peds

    calls = []
    real = peds.pedestrian_step_compiled
    monkeypatch.setattr(
        peds, "pedestrian_step_compiled", lambda *a, **k: calls.append(1) or real(*a, **k)
    )
    core = CrowdCore(EnvConfig(scenario="dense-ped", depth=False, terminate_on_r_c=False))
    teacher = Teacher(core)
    core.reset(1001)
    core.step(teacher.commands())
    for _ in range(10):
        calls.clear()
        reused = teacher.predict_crowd()
        assert len(calls) == 1  # shifted and extended by one step, not rolled out again
        kept, teacher._forecast = teacher._forecast, None
        np.testing.assert_array_equal(reused, teacher.predict_crowd())  # a fresh roll-out
        teacher._forecast = kept
        core.step(teacher.commands())


def test_wall_clearance_is_within_a_millimetre_of_the_true_distance():
    field = _wall_field()
    rng = np.random.default_rng(0)
    pts = np.column_stack([rng.uniform(0.0, 4.7, 200), rng.uniform(-2.5, 2.5, 200)])
    true = np.abs(pts[:, 0] - 4.9) - 0.177  # the wall's face at x = 4.9
    assert np.max(np.abs(field.wall_clearance(pts) - true)) < 1e-3
