name: static-obstacle
description: One 0.6 m box straight between start and goal (Table 2 oscillation ablation).
world: worlds/open_obstacle.sdf
time_limit_s: 40
robots:
  - profile: turtlebot2
    start: {x: 0.0, y: [-0.2, 0.2], yaw: 0.0}
    goal: {x: 6.0, y: [-0.3, 0.3]}
