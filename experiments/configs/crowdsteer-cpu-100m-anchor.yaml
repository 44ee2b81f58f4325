# Branch of the 100 M-step run (docs/experiments.md, 2026-12-21, "Branch rule: an anchor to the
# cloned start"): crowdsteer-cpu-100m-campaign-start-lr1e-4.yaml with ppo.anchor_coef 10 (every
# sample labelled with the mean action of the line's start, init_checkpoint avg-1550, and fitted
# by the online-label term: MSE in units of the action limits; with the policy's std of ~0.11
# of the limits, 10 x MSE is about 0.15 x KL(start || policy)), resumed from a copy of that
# line's state at its iteration 160. Validation in the Drake Diagram on val-* with 2 episodes per
# scene (seed 7000) at iteration 220 (every: 220), judged against the line's validation at 240.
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
  anchor_coef: 10.0
reward:
  collision_dist_m: 0.24
  collision_dist_static_m: 0.2
validation: {every: 220, scenarios: [val-*], episodes: 2, seed: 7000}
stages:
  - name: generated-worlds
    world: batched
    batch: 64
    iterations: 6200
    steps_per_iteration: 16384
    generated: {preset: tight, count: 24, seed: 1, refresh_every: 20, mix_preset: crowd,
                mix_share: 0.25}
