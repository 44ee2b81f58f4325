# The shipped 'lidar' checkpoint's recipe: Fan et al.'s network and cooperative multi-robot scene,
# warm-started by behaviour cloning of DWA to fit the CPU budget, then Fan's clipped PPO.
method: lidar
seed: 0
workers: 2
backend: local
checkpoint_every: 2
pretrain: {steps: 8000, epochs: 20}
ppo: {objective: clip, clip: 0.1, epochs: 2, minibatch: 1024, lr: 0.00005, entropy_coef: 0.0005}
stages:
  - {name: cooperative, scenarios: [train-fan], iterations: 12, steps_per_iteration: 4096, world: drake}
