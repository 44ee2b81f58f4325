name: narrow-ped-blind
description: "Stress variant of Narrow-Ped, not in Table 1: 8 robot-blind pedestrians walk toward the robot down the middle of a 1.4 m corridor (LPS < 1.5 m); the privileged teacher solved 1 of 10."
world: worlds/narrow_corridor.sdf
time_limit_s: 90
lps_m: 1.5
lps_source: static
robots:
  - profile: turtlebot2
    start: {x: 0.0, y: [-0.2, 0.2], yaw: 0.0}
    goal: {x: 14.5, y: 0.0}
pedestrians:
  - count: 8
    spawn: {x: [5.0, 15.5], y: [-0.3, 0.3]}
    route: [[-0.8, 0.0]]
    route_jitter_m: 0.15
    speed_mean: 1.2
    speed_std: 0.15
    start_time_s: [0.0, 8.0]
