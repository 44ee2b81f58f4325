# Learning check, warm-start path: DWA demonstrations (6,000 samples, DART noise) cloned into the
# lidar network, two critic-only PPO iterations (so the first policy steps use a fitted baseline),
# then six PPO actor iterations (the paper's adaptive-KL objective), 2,048 samples each, with
# gamma 0.999: a horizon longer than the 300-step episode, so that missing the goal costs the
# full +20 and PPO does not trade arriving for orbiting (seeds 0-5: 1.0/1.0/1.0/0.9/1.0/0.8
# success after PPO on held-out seeds 5000-5019 of `empty`, 2026-12-14). The test asserts >= 0.8
# after PPO with seed 0. How the settings were found: docs/experiments.md, "The empty-lidar-bc
# config's history" (2026-12-20).
method: lidar
seed: 0
workers: 2
backend: local
checkpoint_every: 5
pretrain: {steps: 6000, epochs: 30, log_std: -1.6, value_iterations: 2}
ppo: {objective: kl, epochs: 4, minibatch: 256, lr: 0.0001, entropy_coef: 0.0, kl_target: 0.005, gae_lambda: 0.99, gamma: 0.999}
stages:
  - {name: empty, scenarios: [empty], iterations: 8, steps_per_iteration: 2048, world: drake}
