"""Four robots in one diagram, each closed-loop with a GoToGoal LeafSystem; writes a plot.

Run: python examples/circle_goal_controller.py  (writes circle.png)
"""

from crowdsteer.evaluation.episode import make_controllers, run_episode
from crowdsteer.evaluation.viz import plot_trajectories
from crowdsteer.world.builder import build_world
from crowdsteer.world.scenario import load_scenario

scenario = load_scenario("circle")
world = build_world(scenario, controllers=make_controllers("goal", scenario))
result = run_episode(world, seed=0)
print("outcomes:", result.outcomes, "times:", result.outcome_times_s)
print("wrote", plot_trajectories(world.static_map, [result], "circle.png", "circle, go-to-goal"))
