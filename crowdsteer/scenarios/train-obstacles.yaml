name: train-obstacles
description: "Training stage 2: random goal among standing people and randomly walking pedestrians."
world: worlds/train_room.sdf
time_limit_s: 45
robots:
  - profile: turtlebot2
    start: {x: [-6.0, -4.0], y: [-6.0, 6.0], yaw: [-1.0, 1.0]}
    goal: {x: [4.0, 6.0], y: [-6.0, 6.0]}
pedestrians:
  - count: 5
    behaviour: stand
    spawn: {x: [-2.5, 2.5], y: [-6.0, 6.0]}
  - count: 6
    pairs: 1
    spawn: {x: [-6.0, 6.0], y: [-6.0, 6.0]}
    route: [[-5.0, -5.0], [5.0, -5.0], [5.0, 5.0], [-5.0, 5.0]]
    route_jitter_m: 1.5
    end: loop
    speed_mean: 1.2
