# Fan et al.'s recipe for the lidar-only baseline: cooperative robots only (no pedestrians),
# PPO with their hyperparameters (horizon 128, gamma 0.99, lambda 0.95, batch 1024, 2 epochs,
# clip 0.1, entropy 5e-4, lr 5e-5). Fan et al. trained for days; budget accordingly.
method: lidar
seed: 0
workers: 2
backend: local
checkpoint_every: 10
ppo: {objective: clip, clip: 0.1, epochs: 2, minibatch: 1024, lr: 0.00005, entropy_coef: 0.0005}
stages:
  - {name: cooperative, scenarios: [train-fan], iterations: 500, steps_per_iteration: 8192, world: drake}
