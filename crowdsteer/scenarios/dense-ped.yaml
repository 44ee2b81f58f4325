name: dense-ped
description: 18 robot-blind pedestrians, three oncoming ranks and walkers ahead, some in pairs, in a 6 m corridor (LPS < 1 m).
world: worlds/dense_corridor.sdf
time_limit_s: 120
lps_m: 1.0
lps_source: crowd
robots:
  - profile: turtlebot2
    start: {x: 0.0, y: [-0.5, 0.5], yaw: 0.0}
    goal: {x: 15.0, y: [-0.5, 0.5]}
pedestrians:
  # Ranks of four across the corridor: 0.9 m between neighbours, 0.65 m to the walls.
  - count: 4
    layout: row
    pairs: 1
    spawn: {x: [6.0, 7.0], y: [-2.1, 2.1]}
    route: [[-0.8, 0.0]]
    route_jitter_m: 0.2
    speed_mean: 1.2
  - count: 4
    layout: row
    spawn: {x: [10.0, 11.0], y: [-2.1, 2.1]}
    route: [[-0.8, 0.0]]
    route_jitter_m: 0.2
    speed_mean: 1.3
  - count: 4
    layout: row
    pairs: 1
    spawn: {x: [14.0, 15.0], y: [-2.1, 2.1]}
    route: [[-0.8, 0.0]]
    route_jitter_m: 0.2
    speed_mean: 1.25
  # Walking the robot's way, slower, two pairs.
  - count: 6
    pairs: 2
    spawn: {x: [2.5, 9.0], y: [-2.5, 2.5]}
    route: [[17.5, 0.0]]
    route_jitter_m: 2.0
    speed_mean: 0.9
    speed_std: 0.15
