name: val2-ranks-4
description: 'Generated scene (crowdsteer.world.procgen, seed 1000004): 0 turns, 0 branches, 0 obstacles,
  12 people.'
world: worlds/val2-ranks-4.sdf
time_limit_s: 71.457
robots:
- profile: turtlebot2
  start:
    x: 0.0
    y:
    - -0.15
    - 0.15
    yaw:
    - -0.2
    - 0.2
  goal:
    x: 16.083
    y: 0.0
pedestrians:
- count: 2
  spawn:
    x:
    - -2.2
    - -1.0
    y:
    - -2.075
    - 2.075
  route:
  - - 16.583
    - 0.0
  speed_mean: 1.31
  speed_std: 0.1
  robot_aware: false
  route_jitter_m: 0.2
  start_time_s:
  - 0.0
  - 4.0
- count: 2
  spawn:
    x:
    - 5.817
    - 8.817
    y:
    - -1.975
    - 1.975
  route:
  - - 0.0
    - 0.0
  - - -1.5
    - 0.0
  speed_mean: 1.278
  speed_std: 0.1
  robot_aware: false
  pairs: 1
  route_jitter_m: 0.3
- count: 2
  spawn:
    x:
    - 10.69
    - 13.69
    y:
    - -1.975
    - 1.975
  route:
  - - 0.0
    - 0.0
  - - -1.5
    - 0.0
  speed_mean: 1.216
  speed_std: 0.1
  robot_aware: false
  pairs: 1
  route_jitter_m: 0.3
- count: 6
  spawn:
    x:
    - 11.881
    - 12.881
    y:
    - -2.025
    - 2.025
  route:
  - - -1.5
    - 0.0
  speed_mean: 1.115
  speed_std: 0.1
  robot_aware: false
  layout: row
  pairs: 0
  route_jitter_m: 0.2
