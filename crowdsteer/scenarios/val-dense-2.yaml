name: val-dense-2
description: 'Generated scene (crowdsteer.world.procgen, seed 1000002): 0 turns, 0 branches, 0 obstacles,
  11 people.'
world: worlds/val-dense-2.sdf
time_limit_s: 65.147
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
    x: 13.559
    y: 0.0
pedestrians:
- count: 1
  spawn:
    x:
    - 4.79
    - 7.79
    y:
    - -2.23
    - 2.23
  route:
  - - 0.0
    - 0.0
  - - -1.5
    - 0.0
  speed_mean: 0.824
  speed_std: 0.1
  robot_aware: false
  route_jitter_m: 0.5
- count: 2
  spawn:
    x:
    - 9.992
    - 12.992
    y:
    - -2.23
    - 2.23
  route:
  - - 0.0
    - 0.0
  - - -1.5
    - 0.0
  speed_mean: 1.293
  speed_std: 0.1
  robot_aware: false
  pairs: 1
  route_jitter_m: 0.3
- count: 6
  spawn:
    x:
    - 5.574
    - 6.574
    y:
    - -2.28
    - 2.28
  route:
  - - -1.5
    - 0.0
  speed_mean: 1.186
  speed_std: 0.1
  robot_aware: false
  layout: row
  pairs: 1
  route_jitter_m: 0.2
- count: 2
  spawn:
    x:
    - 10.774
    - 13.774
    y:
    - -2.23
    - 2.23
  route:
  - - 0.0
    - 0.0
  - - -1.5
    - 0.0
  speed_mean: 0.877
  speed_std: 0.1
  robot_aware: false
  pairs: 1
  route_jitter_m: 0.3
