name: train-static-random
description: "Training stage 1b: the stage-1 wall scene with random starts and goals for both robots."
world: worlds/train_static.sdf
time_limit_s: 40
robots:
  - profile: turtlebot2
    start: {x: [-1.5, 1.5], y: [-4.5, 4.5], yaw: [-3.14, 3.14]}
    goal: {x: [4.5, 8.5], y: [-4.5, 4.5]}
  - profile: turtlebot2
    start: {x: [-1.5, 1.5], y: [-4.5, 4.5], yaw: [-3.14, 3.14]}
    goal: {x: [4.5, 8.5], y: [-4.5, 4.5]}
