# Table 2's ablation in the batched world (docs/experiments.md, 2026-12-21, "Table 2's pair
# from the 100 M-step line"): crowdsteer-cpu-100m-campaign-start-lr1e-4.yaml with r_osc off
# (reward.use_osc: false), resumed from a copy of that line's state at its iteration 160 and
# run to 220; its twin with r_osc is the line itself over the same 60 iterations (the same
# scene blocks and seeds). No validation: Table 2 takes each at iteration 220, unselected.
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
  entropy_coef: 0.0
reward:
  use_osc: false
  collision_dist_m: 0.24
  collision_dist_static_m: 0.2
validation: {every: 0, scenarios: [val-*], episodes: 2, seed: 7000}
stages:
  - name: generated-worlds
    world: batched
    batch: 64
    iterations: 6200
    steps_per_iteration: 16384
    generated: {preset: tight, count: 24, seed: 1, refresh_every: 20, mix_preset: crowd,
                mix_share: 0.25}
