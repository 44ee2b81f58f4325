name: replay
description: The robot crosses a recorded real crowd (ETH university entrance, ETH/UCY format).
world: worlds/plaza.sdf
time_limit_s: 60
robots:
  - profile: turtlebot2
    start: {x: -6.0, y: [-0.5, 0.5], yaw: 0.0}
    goal: {x: 6.0, y: [-0.5, 0.5]}
recorded_crowd:
  file: eth_ucy/biwi_eth.txt
  frame_period_s: 0.4
  # Centres the recording's busiest 2 m cell (x 10-12, y 4-6) on the world origin.
  offset: [-11.0, -5.0]
  yaw_deg: 0.0
  time_offset_s: [0.0, 300.0]
