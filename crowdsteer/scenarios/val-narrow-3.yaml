name: val-narrow-3
description: 'Generated scene (crowdsteer.world.procgen, seed 1000003): 0 turns, 0 branches, 0 obstacles,
  3 people.'
world: worlds/val-narrow-3.sdf
time_limit_s: 43.848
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
    x: 5.039
    y: 0.0
pedestrians:
- count: 1
  spawn:
    x:
    - 3.0
    - 5.539
    y:
    - 0.387
    - 0.487
  route:
  - - 0.0
    - 0.437
  - - -1.5
    - 0.437
  speed_mean: 0.896
  speed_std: 0.05
  robot_aware: false
  spawn_spacing_m: 1.5
  route_jitter_m: 0.05
- count: 1
  spawn:
    x:
    - 3.0
    - 5.539
    y:
    - 0.387
    - 0.487
  route:
  - - 0.0
    - 0.437
  - - -1.5
    - 0.437
  speed_mean: 1.206
  speed_std: 0.05
  robot_aware: false
  spawn_spacing_m: 1.5
  route_jitter_m: 0.05
- count: 1
  spawn:
    x:
    - 3.0
    - 5.539
    y:
    - 0.387
    - 0.487
  route:
  - - 0.0
    - 0.437
  - - -1.5
    - 0.437
  speed_mean: 0.662
  speed_std: 0.05
  robot_aware: false
  spawn_spacing_m: 1.5
  route_jitter_m: 0.05
