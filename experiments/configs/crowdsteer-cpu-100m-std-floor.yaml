# Branch of the 100 M-step run (docs/experiments.md, 2026-12-21, "Branch rule: a floor under the
# policy's log-std"): the line's config (crowdsteer-cpu-100m-carry.yaml) with ppo.log_std_min
# -1.6, the log-std the campaign gave its policy after cloning. The line's cloned start explores
# with log-std -2.28 / -2.17 (v / w; a tenth of each action range) and PPO with no entropy
# bonus has not widened it in 565 iterations. Resumed from a copy of the line's state at its
# iteration 565; judged against the line at 640 (validation in the Diagram, val-* x 2, seed 7000):
# 0.615 against 0.521 (15 / 6 paired, p = 0.078; walker categories 17 against 12 of 48).
# Adopted as the 100 M-step run's line at its iteration 640 (docs/experiments.md, 2026-12-21).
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
  lr: 0.0001
  log_std_min: -1.6
  entropy_coef: 0.0
reward:
  collision_dist_m: 0.24
  collision_dist_static_m: 0.2
validation: {every: 80, scenarios: [val-*], episodes: 2, seed: 7000, keep_snapshots: true}
stages:
  - name: generated-worlds
    world: batched
    batch: 64
    carry_episodes: true
    iterations: 6200
    steps_per_iteration: 16384
    generated: {preset: tight, count: 24, seed: 1, refresh_every: 20, mix_preset: crowd,
                mix_share: 0.25}
