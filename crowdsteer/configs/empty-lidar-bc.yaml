# Same as empty-lidar, warm-started by behaviour cloning of DWA (crowdsteer/imitation.py).
method: lidar
seed: 0
workers: 2
backend: local
checkpoint_every: 5
pretrain: {steps: 6000, epochs: 30}
ppo: {objective: kl, epochs: 4, minibatch: 256, lr: 0.0003, entropy_coef: 0.0}
stages:
  - {name: empty, scenarios: [empty], iterations: 5, steps_per_iteration: 2048}
