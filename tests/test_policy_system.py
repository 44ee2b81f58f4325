"""The policy LeafSystem: same observations as the training environment, safe on faulty sensors."""

from __future__ import annotations

import numpy as np
import pytest
import torch
from crowdsteer.systems.policy import PolicyController

from crowdsteer.evaluation.methods import sensors_for
from crowdsteer.learn.env import observation_spec
from crowdsteer.learn.networks import make_network
from crowdsteer.world.builder import advance_one_step, build_world, static_map_of
from crowdsteer.world.observation import ObservationBuilder
from crowdsteer.world.robots import RobotLimits
from crowdsteer.world.scenario import load_scenario

LIMITS = RobotLimits(0.0, 1.0, 0.4)


@pytest.mark.parametrize("frames", [3, 6])  # the paper's stack, and a longer network.frames
def test_observation_in_diagram_matches_environment_builder(frames):
    torch.manual_seed(0)
    sc = load_scenario("narrow-ped")
    ctrl = PolicyController(make_network("crowdsteer-cpu", frames=frames), LIMITS, sc.dt_s)
    lidar, depth = sensors_for([ctrl])
    world = build_world(sc, lidar=lidar, depth=depth, controllers=[ctrl])
    sim = world.make_simulator()
    ctx = sim.get_mutable_context()
    world.reset(ctx, world.sample(3))
    sim.Initialize()
    d = world.diagram
    builder = ObservationBuilder(observation_spec(sc), frames=frames)
    cctx = ctrl.GetMyContextFromRoot(ctx)
    for k in range(12):
        state = d.GetOutputPort("robot0_state").Eval(ctx)
        ref = builder.observe(
            state,
            d.GetOutputPort("target").Eval(ctx),
            d.GetOutputPort("robot0_ranges").Eval(ctx),
            d.GetOutputPort("robot0_depth").Eval(ctx),
            reset=(k == 0),
        )
        got = ctrl.observation(cctx)
        assert got["lidar"].shape[0] == got["depth"].shape[0] == frames
        for key in ("lidar", "depth", "goal", "velocity"):
            np.testing.assert_allclose(got[key], ref[key], atol=1e-6, err_msg=f"{key} step {k}")
        advance_one_step(sim, sc.dt_s)
    assert state[0] != 0.0  # the policy drove the robot


@pytest.mark.parametrize("method", ["crowdsteer-cpu", "lidar", "depth", "depth-cpu"])
def test_faulty_sensors_give_finite_commands_in_limits(method):
    torch.manual_seed(1)
    model = make_network(method).eval()
    ctrl = PolicyController(model, LIMITS)
    ctx = ctrl.CreateDefaultContext()
    ctrl.GetInputPort("state").FixValue(ctx, [0, 0, 0, np.nan, np.inf])
    ctrl.GetInputPort("target").FixValue(ctx, [np.nan, 1e9])
    if ctrl.HasInputPort("ranges"):
        r = np.full(512, np.nan)
        r[::3] = np.inf
        r[1::3] = -5.0
        ctrl.GetInputPort("ranges").FixValue(ctx, r)
    if ctrl.HasInputPort("depth"):
        from pydrake.common.value import AbstractValue

        blank = np.full((120, 150), np.nan, np.float32)
        ctrl.GetInputPort("depth").FixValue(ctx, AbstractValue.Make(blank))
    obs = ctrl.observation(ctx)
    assert all(np.all(np.isfinite(v)) for v in obs.values())
    cmd = ctrl.GetOutputPort("command").Eval(ctx)
    # the command is the network's mean action on the cleaned observation (a faulty reading
    # must not turn into NaN or a fallback), within the limits
    with torch.no_grad():
        x = {k: torch.from_numpy(np.asarray(v, np.float32))[None] for k, v in obs.items()}
        mean = model.mean(x)[0].numpy()
    np.testing.assert_allclose(
        cmd,
        np.clip(mean, [LIMITS.v_min, -LIMITS.w_max], [LIMITS.v_max, LIMITS.w_max]),
        rtol=1e-5,
        atol=1e-6,
    )


def test_dwa_survives_faulty_scan():
    from crowdsteer.systems.dwa import DwaController

    sc = load_scenario("narrow-static")
    ctrl = DwaController.for_scenario(sc, 0, static_map_of(sc))
    ctx = ctrl.CreateDefaultContext()
    ctrl.GetInputPort("state").FixValue(ctx, [0, 0, 0, np.nan, 0])
    ctrl.GetInputPort("target").FixValue(ctx, [6.5, 0])
    r = np.full(512, np.nan)
    r[::2] = -1.0
    ctrl.GetInputPort("ranges").FixValue(ctx, r)
    cmd = ctrl.GetOutputPort("command").Eval(ctx)
    assert np.all(np.isfinite(cmd)) and 0.0 <= cmd[0] <= 1.0 and abs(cmd[1]) <= 0.4
