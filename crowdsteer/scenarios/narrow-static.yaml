name: narrow-static
description: 2.4 m corridor with two blocks leaving 0.65 m gaps on alternate sides (LPS < 0.7 m).
world: worlds/narrow_static.sdf
time_limit_s: 90
lps_m: 0.7
lps_source: static
robots:
  - profile: turtlebot2
    start: {x: 0.0, y: [-0.2, 0.2], yaw: [-0.2, 0.2]}
    goal: {x: 6.5, y: [-0.2, 0.2]}
