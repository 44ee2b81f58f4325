name: narrow-ped
description: 8 robot-blind pedestrians walk toward the robot in two files along the walls of a 2.4 m corridor, leaving less than 1.5 m to pass (LPS < 1.5 m).
# Narrow-Ped of the paper: "8 pedestrians walking opposite to the robot in a narrow corridor",
# LPS < 1.5 m, a path of ~15 m. People walking down a corridor toward someone keep to its sides
# in files; here two files of four walk toward the robot, about 1 m apart, so a walker leaves
# 1.44-1.5 m of corridor on its open side. Every walker is robot-blind (the robot takes full
# responsibility, as in the paper) and walks at about the same pace as its file, spawned at
# least 1.5 m behind the one ahead: closer, the social force shoves walkers out of their file.
# Each file's route is a lane of points 3 m apart: with a single far target the social
# force's wall term drifted walkers to the corridor's middle within seconds.
# Calibration (2026-12-16, docs/experiments.md): DWA near the paper's 0.1, the privileged
# teacher >= 0.9. The blind variant of the former layout is narrow-ped-blind.
world: worlds/lane_corridor.sdf
time_limit_s: 90
lps_m: 1.5
lps_source: crowd
robots:
  - profile: turtlebot2
    start: {x: 0.0, y: [-0.2, 0.2], yaw: 0.0}
    goal: {x: 14.5, y: 0.0}
pedestrians:
  # The file on the robot's left (the walkers' right).
  - count: 4
    spawn: {x: [4.0, 15.5], y: [0.48, 0.54]}
    route: [[13.0, 0.51], [10.0, 0.51], [7.0, 0.51], [4.0, 0.51], [1.0, 0.51], [-0.8, 0.51]]
    route_start: ahead  # each walker keeps to its lane from where it stands
    route_jitter_m: 0.05
    speed_mean: 1.2
    speed_std: 0.05
    spawn_spacing_m: 1.5
  # The file on the robot's right.
  - count: 4
    spawn: {x: [4.0, 15.5], y: [-0.54, -0.48]}
    route: [[13.0, -0.51], [10.0, -0.51], [7.0, -0.51], [4.0, -0.51], [1.0, -0.51], [-0.8, -0.51]]
    route_start: ahead  # each walker keeps to its lane from where it stands
    route_jitter_m: 0.05
    speed_mean: 1.2
    speed_std: 0.05
    spawn_spacing_m: 1.5
