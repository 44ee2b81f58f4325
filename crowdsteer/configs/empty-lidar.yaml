# Learning check: the lidar network learns to reach goals 3-5 m away on the open floor.
method: lidar
seed: 0
workers: 2
backend: local
checkpoint_every: 5
ppo: {objective: kl, epochs: 4, minibatch: 256, lr: 0.001, entropy_coef: 0.0}
stages:
  - {name: empty, scenarios: [empty], iterations: 20, steps_per_iteration: 2048}
