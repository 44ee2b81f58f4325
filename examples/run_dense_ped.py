"""Build the dense-ped diagram directly from Python, drive robot 0 with the go-to-goal law from
outside the diagram (as a learning loop would), and print what its sensors see.

Run: python examples/run_dense_ped.py
"""

import numpy as np
from crowdsteer.systems.controllers import go_to_goal

from crowdsteer.world.builder import advance_one_step, build_world
from crowdsteer.world.robots import RobotLimits
from crowdsteer.world.scenario import load_scenario

scenario = load_scenario("dense-ped")
world = build_world(scenario)  # robot0_command is an exported input port
simulator = world.make_simulator()
context = simulator.get_mutable_context()
world.reset(context, world.sample(seed=0))
simulator.Initialize()

d = world.diagram
limits = RobotLimits(scenario.limits.v_min, scenario.limits.v_max, scenario.limits.w_max)
for step in range(80):
    state = d.GetOutputPort("robot0_state").Eval(context)
    ranges = d.GetOutputPort("robot0_ranges").Eval(context)  # (512,) metres
    depth = d.GetOutputPort("robot0_depth").Eval(context)  # (120, 150) metres
    if step % 10 == 0:
        print(
            f"t={context.get_time():4.1f}s  x={state[0]:5.2f} y={state[1]:5.2f}  "
            f"closest lidar return {ranges.min():.2f} m  median depth {np.median(depth):.2f} m"
        )
    command = go_to_goal(state, d.GetOutputPort("target").Eval(context), limits)
    d.GetInputPort("robot0_command").FixValue(context, command)
    advance_one_step(simulator, scenario.dt_s)
    outcome = int(d.GetOutputPort("outcome").Eval(context)[0])
    if outcome:
        print(f"episode over at t={context.get_time():.1f}s: outcome code {outcome}")
        break
