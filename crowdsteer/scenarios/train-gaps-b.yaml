name: train-gaps-b
description: "Training, narrow passages: three partitions with 0.70-1.00 m gaps (north wall, south wall, off-centre) in a 3 m corridor."
world: worlds/train_gaps.sdf
time_limit_s: 60
robots:
  - profile: turtlebot2
    start: {x: [9.0, 9.8], y: [-1.0, 1.0], yaw: [-0.6, 0.6]}
    goal: {x: [18.0, 19.2], y: [-1.0, 1.0]}
