name: empty
description: Walled 16 m hall, nothing inside; goal 3-5 m away (Table 2 oscillation ablation, learning smoke test).
world: worlds/open.sdf
time_limit_s: 30
robots:
  - profile: turtlebot2
    start: {x: 0.0, y: 0.0, yaw: [-1.0, 1.0]}
    goal: {x: [3.0, 5.0], y: [-2.0, 2.0]}
