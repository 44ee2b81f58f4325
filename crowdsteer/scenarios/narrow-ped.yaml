name: narrow-ped
description: 8 robot-blind pedestrians walk toward the robot in two files along the walls of a 2.2 m corridor, leaving less than 1.5 m to pass (LPS < 1.5 m).
# Narrow-Ped of the paper: "8 pedestrians walking opposite to the robot in a narrow corridor",
# LPS < 1.5 m, a path of ~15 m. People walking down a corridor toward someone keep to its sides
# in files; here two files of four walk toward the robot, 1.05 m apart, so a walker leaves
# 1.3-1.45 m of corridor on its open side. Every walker is robot-blind (the robot takes full
# responsibility, as in the paper) and walks at about the same pace as its file, spawned at
# least 1.5 m behind the one ahead: closer, the social force shoves walkers out of their file.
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
    spawn: {x: [4.0, 15.5], y: [0.45, 0.6]}
    route: [[-0.8, 0.525]]
    route_jitter_m: 0.1
    speed_mean: 1.2
    speed_std: 0.05
    spawn_spacing_m: 1.5
  # The file on the robot's right.
  - count: 4
    spawn: {x: [4.0, 15.5], y: [-0.6, -0.45]}
    route: [[-0.8, -0.525]]
    route_jitter_m: 0.1
    speed_mean: 1.2
    speed_std: 0.05
    spawn_spacing_m: 1.5
