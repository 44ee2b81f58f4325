name: occluded-ped
description: 2 m corridor with three sharp turns, a pillar in each leg leaving 0.9 m gaps; robot-blind pedestrians keeping to their right come round the corners toward the robot (LPS < 1 m).
# Occluded-Ped of the paper: sharp turns, static obstacles, pedestrians hidden by walls until
# they are close, LPS < 1 m, a path of ~27 m. Four legs joined by right-angle turns; in each of
# the first three a 0.2 m pillar stands mid-corridor, leaving a 0.9 m gap on either side (the
# LPS). Walkers keep to their right, as people do in corridors and round pillars, and appear
# round a corner walking toward the robot; they are robot-blind (the robot takes full
# responsibility, as in the paper). A robot that keeps to its own right passes them; one in
# their lane, or in their gap at a pillar, is walked into.
# Calibration (2026-12-16, docs/experiments.md): DWA near the paper's 0.5, the privileged
# teacher >= 0.9. The former layout (centre-line walkers, one-sided pinches) is
# occluded-ped-blind.
world: worlds/occluded_pillars.sdf
time_limit_s: 150
lps_m: 1.0
lps_source: static
robots:
  - profile: turtlebot2
    start: {x: 0.0, y: [-0.3, 0.3], yaw: 0.0}
    goal: {x: 16.0, y: 11.0}
    waypoints: [[8.0, 0.0], [8.0, 7.0], [16.0, 7.0]]
pedestrians:
  # Round the first corner: down leg B on its west side, then west along leg A's north side.
  - count: 2
    spawn: {x: [7.3, 7.6], y: [5.5, 7.5]}
    route: [[7.45, 3.5], [7.45, 0.5], [-0.5, 0.5]]
    route_jitter_m: 0.1
    speed_mean: 1.1
    start_time_s: [4.0, 14.0]
  # Round the second corner: west along leg C's north side, then down leg B's west side.
  - count: 2
    spawn: {x: [13.5, 16.5], y: [7.3, 7.7]}
    route: [[12.0, 7.55], [7.5, 7.5], [7.45, 3.5], [7.45, 0.5]]
    route_jitter_m: 0.1
    speed_mean: 1.1
    start_time_s: [14.0, 28.0]
  # In the last leg: south on its west side, then west along leg C.
  - count: 1
    spawn: {x: [15.3, 15.7], y: [10.0, 11.5]}
    route: [[15.5, 7.5], [12.0, 7.55], [7.5, 7.5]]
    speed_mean: 1.0
    start_time_s: [25.0, 40.0]
