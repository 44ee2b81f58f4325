name: train-static
description: "Training stage 1a: two robots share a policy, fixed starts and goals, one wall in the way."
world: worlds/train_static.sdf
time_limit_s: 40
robots:
  - {profile: turtlebot2, start: {x: 0.0, y: 0.7, yaw: 0.0}, goal: {x: 6.0, y: 0.7}}
  - {profile: turtlebot2, start: {x: 0.0, y: -0.7, yaw: 0.0}, goal: {x: 6.0, y: -0.7}}
