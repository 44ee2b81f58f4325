# Branch of the 100 M-step run (crowdsteer-cpu-100m.yaml) from its iteration-380 state: 96
# generated scenes per 20-iteration block instead of 24 (72 tight, 24 crowd), for iterations
# 380-439, without validation (the branch is judged on held-out generated scenes at 440 by
# experiments/scripts/heldout_generalization.py; rule in docs/experiments.md, 2026-12-20).
method: crowdsteer-cpu
seed: 20261221
workers: 2
backend: local
checkpoint_every: 5
init_checkpoint: experiments/gap-run/policy.pt
network: {critic: privileged}
ppo:
  objective: clip
  clip: 0.2
  epochs: 1
  # 256 from iteration 100 (1024 before): 64 gradient steps per iteration instead of 16 at the
  # same compute; adopted by the rule of its branch (docs/experiments.md, 2026-12-20).
  minibatch: 256
  lr: 0.0003
  entropy_coef: 0.0
reward:
  collision_dist_m: 0.24
  collision_dist_static_m: 0.2
validation: {every: 0, scenarios: [val-*], episodes: 2, seed: 7000}
stages:
  - name: generated-worlds
    world: batched
    batch: 64
    iterations: 6200
    steps_per_iteration: 16384
    generated: {preset: tight, count: 96, seed: 1, refresh_every: 20, mix_preset: crowd,
                mix_share: 0.25}
