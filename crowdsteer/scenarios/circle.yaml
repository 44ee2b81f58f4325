name: circle
description: Four robots swap to antipodal points of a 4 m circle, each taking full responsibility.
world: worlds/open.sdf
time_limit_s: 60
robots:
  - {profile: turtlebot2, start: {x: 4.0, y: 0.0, yaw: 3.14159}, goal: {x: -4.0, y: 0.0}}
  - {profile: turtlebot2, start: {x: 0.0, y: 4.0, yaw: -1.5708}, goal: {x: 0.0, y: -4.0}}
  - {profile: turtlebot2, start: {x: -4.0, y: 0.0, yaw: 0.0}, goal: {x: 4.0, y: 0.0}}
  - {profile: turtlebot2, start: {x: 0.0, y: -4.0, yaw: 1.5708}, goal: {x: 0.0, y: 4.0}}
