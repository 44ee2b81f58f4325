"""Drop a trained CrowdSteer policy into a Drake diagram you build yourself.

The policy is a LeafSystem (crowdsteer.systems.policy.PolicyController): inputs ``state``
(x, y, yaw, v, w in W), ``target`` (x, y in W), ``ranges`` (lidar, m) and ``depth`` (image, m);
output ``command`` (v m/s, w rad/s). Here it is wired by hand to the world's exported ports
instead of through ``build_world(controllers=...)``, to show the ports.

Run: python examples/policy_in_diagram.py [CHECKPOINT]   (default: models/crowdsteer-cpu.pt)
"""

import sys

import numpy as np
from crowdsteer.systems.policy import PolicyController
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import Demultiplexer

from crowdsteer.evaluation.methods import default_checkpoint
from crowdsteer.learn.checkpoint import load_policy
from crowdsteer.world.builder import advance_one_step, build_world
from crowdsteer.world.robots import RobotLimits
from crowdsteer.world.scenario import load_scenario

path = sys.argv[1] if len(sys.argv) > 1 else default_checkpoint("crowdsteer-cpu")
model = load_policy(path)
scenario = load_scenario("narrow-ped")
world = build_world(scenario, lidar=True, depth=model.spec.depth)  # exports robot0_command

builder = DiagramBuilder()
inner = builder.AddSystem(world.diagram)
lim = scenario.limits
policy = builder.AddSystem(PolicyController(model, RobotLimits(lim.v_min, lim.v_max, lim.w_max)))
targets = builder.AddSystem(Demultiplexer([2] * world.num_robots))
builder.Connect(inner.GetOutputPort("target"), targets.get_input_port())
builder.Connect(targets.get_output_port(0), policy.GetInputPort("target"))
builder.Connect(inner.GetOutputPort("robot0_state"), policy.GetInputPort("state"))
builder.Connect(inner.GetOutputPort("robot0_ranges"), policy.GetInputPort("ranges"))
if model.spec.depth:
    builder.Connect(inner.GetOutputPort("robot0_depth"), policy.GetInputPort("depth"))
builder.Connect(policy.GetOutputPort("command"), inner.GetInputPort("robot0_command"))
diagram = builder.Build()

sim = Simulator(diagram)
ctx = sim.get_mutable_context()
ctx.SetTime(0.0)
world.reset(inner.GetMyMutableContextFromRoot(ctx), world.sample(seed=0))
policy.reset(policy.GetMyMutableContextFromRoot(ctx))
sim.Initialize()
outcome_port = inner.GetOutputPort("outcome")
while np.all(outcome_port.Eval(inner.GetMyContextFromRoot(ctx)) == 0):
    advance_one_step(sim, scenario.dt_s)
state = inner.GetOutputPort("robot0_state").Eval(inner.GetMyContextFromRoot(ctx))
codes = {1: "goal", 2: "collision", 3: "timeout"}
print(
    f"outcome {codes[int(outcome_port.Eval(inner.GetMyContextFromRoot(ctx))[0])]} "
    f"after {ctx.get_time():.1f} s at x = {state[0]:.2f} m, y = {state[1]:.2f} m"
)
