# Branch of the 100 M-step run (docs/experiments.md, 2026-12-21, "Branch rule: the campaign's
# cloned start"): the recipe of crowdsteer-cpu-100m.yaml (PPO clip with the privileged critic,
# one epoch over 16,384 samples in minibatches of 256, generated tight corridors and 25% crowds
# refreshed every 20 iterations) from the Diagram campaign's weight average at its iteration
# 1550 (experiments/campaign/crowdsteer-cpu-campaign/checkpoints/avg-1550.pt: cloning and
# DAgger labels of the privileged teacher plus PPO, 6.35 M env steps in the Diagram; actor and
# critic taken, a fresh optimizer) instead of the one-hour gap run's weights. Validation in the
# Drake Diagram on val-* with 2 episodes per scene (seed 7000) every 60 iterations, where the
# branch is judged against the main line.
method: crowdsteer-cpu
seed: 20261221
workers: 2
backend: local
checkpoint_every: 5
init_checkpoint: experiments/campaign/crowdsteer-cpu-campaign/checkpoints/avg-1550.pt
network: {critic: privileged}
ppo:
  objective: clip
  clip: 0.2
  epochs: 1
  minibatch: 256
  lr: 0.0003
  entropy_coef: 0.0
reward:
  collision_dist_m: 0.24
  collision_dist_static_m: 0.2
validation: {every: 60, scenarios: [val-*], episodes: 2, seed: 7000}
stages:
  - name: generated-worlds
    world: batched
    batch: 64
    iterations: 6200
    steps_per_iteration: 16384
    generated: {preset: tight, count: 24, seed: 1, refresh_every: 20, mix_preset: crowd,
                mix_share: 0.25}
