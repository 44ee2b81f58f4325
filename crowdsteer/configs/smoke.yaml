# A tiny run that exercises every part of training in well under a minute (CI uses it).
method: lidar
seed: 0
workers: 0
backend: serial
checkpoint_every: 1
ppo: {objective: kl, epochs: 2, minibatch: 64, lr: 0.0003}
stages:
  - {name: empty, scenarios: [empty], iterations: 2, steps_per_iteration: 128, world: drake}
  - {name: static, scenarios: [train-static], iterations: 1, steps_per_iteration: 128, world: drake}
