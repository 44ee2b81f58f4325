# Branch of the 100 M-step run (docs/experiments.md, 2026-12-21, "Branch rule: the line's
# scenes from a start that learned by PPO alone"): the line's scenes and critic
# (crowdsteer-cpu-100m-std-floor.yaml) from the weights of Table 2's twin with r_osc
# (models/crowdsteer-cpu-ppo.pt: 300 iterations, 4.92 M env steps of PPO from random weights on
# the paper's open first-stage scenes, no cloning, no teacher) instead of the campaign's cloned
# average, with that twin's learning rate (3e-4). Judged against the line on two validations per
# side (Diagram, val-* x 2, seed 7000): the branch at its 320 and 400, the line at 880 and 960.
method: crowdsteer-cpu
seed: 20261223
workers: 2
backend: local
checkpoint_every: 5
init_checkpoint: models/crowdsteer-cpu-ppo.pt
network: {critic: privileged}
ppo:
  objective: clip
  clip: 0.2
  epochs: 1
  minibatch: 256
  lr: 0.0003
  log_std_min: -1.6
  entropy_coef: 0.0
reward:
  collision_dist_m: 0.24
  collision_dist_static_m: 0.2
validation: {every: 80, scenarios: [val-*], episodes: 2, seed: 7000}
stages:
  - name: generated-worlds
    world: batched
    batch: 64
    carry_episodes: true
    iterations: 6200
    steps_per_iteration: 16384
    generated: {preset: tight, count: 24, seed: 1, refresh_every: 20, mix_preset: crowd,
                mix_share: 0.25}
