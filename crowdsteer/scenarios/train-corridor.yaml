name: train-corridor
description: "Training stage 3: 2.5 m U-shaped corridor with two sharp turns; pedestrians appear around corners."
world: worlds/train_corridor.sdf
time_limit_s: 90
robots:
  - profile: turtlebot2
    start: {x: 0.0, y: [-0.5, 0.5], yaw: [-0.3, 0.3]}
    goal: {x: 0.5, y: [9.4, 10.4]}
    waypoints: [[10.0, 0.0], [10.0, 9.9]]
pedestrians:
  - count: 2
    spawn: {x: [9.2, 10.8], y: [6.0, 9.5]}
    route: [[10.0, 0.0], [0.0, 0.0]]
    route_jitter_m: 0.4
    start_time_s: [5.0, 15.0]
  - count: 2
    spawn: {x: [2.0, 7.0], y: [9.3, 10.5]}
    route: [[10.0, 9.9], [10.0, 0.0]]
    route_jitter_m: 0.4
    start_time_s: [10.0, 25.0]
