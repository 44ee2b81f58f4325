# The depth-cpu row retrained in the batched world by on-policy distillation (docs/experiments.md,
# 2026-12-21, "Plan: the lidar and depth-cpu rows distilled from crowdsteer-cpu"): a depth-cpu
# network from random (seeded) weights drives the line's scene blocks (24 generated scenes,
# tight and 25% crowd, a new block every 20 iterations) while every sample is labelled with the
# mean action of models/crowdsteer-cpu.pt (the 100 M-step line's iteration 60; the batched world
# records its lidar and depth beside what the student reads) and fitted with weight 10 beside
# PPO's clipped surrogate and the privileged critic. Validation in the Drake Diagram on val-*
# with 2 episodes per scene (seed 7000) every 30 iterations.
method: depth-cpu
seed: 20261221
workers: 2
backend: local
checkpoint_every: 5
network: {critic: privileged}
ppo:
  objective: clip
  clip: 0.2
  epochs: 1
  minibatch: 256
  lr: 0.0003
  entropy_coef: 0.0
  anchor_coef: 10.0
  anchor_checkpoint: models/crowdsteer-cpu.pt
reward:
  collision_dist_m: 0.24
  collision_dist_static_m: 0.2
validation: {every: 30, scenarios: [val-*], episodes: 2, seed: 7000}
stages:
  - name: generated-worlds
    world: batched
    batch: 64
    iterations: 6200
    steps_per_iteration: 16384
    generated: {preset: tight, count: 24, seed: 1, refresh_every: 20, mix_preset: crowd,
                mix_share: 0.25}
