name: train-crowd
description: "Training crowds: 14 robot-blind walkers in a 4.5 m corridor, most oncoming at random places and times, some pairs, a few walking the robot's way (not a test layout)."
world: worlds/train_crowd.sdf
time_limit_s: 90
robots:
  - profile: turtlebot2
    start: {x: 0.0, y: [-1.5, 1.5], yaw: [-0.4, 0.4]}
    goal: {x: [18.0, 19.5], y: [-1.5, 1.5]}
pedestrians:
  - count: 10
    pairs: 2
    spawn: {x: [5.0, 20.0], y: [-1.8, 1.8]}
    route: [[-0.5, 0.0]]
    route_jitter_m: 1.5
    speed_mean: 1.2
    speed_std: 0.2
    start_time_s: [0.0, 10.0]
  - count: 4
    spawn: {x: [2.0, 10.0], y: [-1.8, 1.8]}
    route: [[20.5, 0.0]]
    route_jitter_m: 1.5
    speed_mean: 0.8
    speed_std: 0.15
