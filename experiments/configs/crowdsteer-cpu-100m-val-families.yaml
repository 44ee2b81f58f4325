# Branch of the 100 M-step run (docs/experiments.md, 2026-12-21, "Branch rule: training scenes
# from the validation families' generators"): crowdsteer-cpu-100m-campaign-start-lr1e-4.yaml with
# 18 of the 24 scenes of a block drawn from the generator presets of the six validation
# categories (chicane, pinch, static, narrow, occluded, dense: 3 each, training seeds below
# the validation suite's) and 6 from "tight" (no "crowd"), resumed from a copy of that line's
# state at its iteration 160. Validation in the Drake Diagram on val-* with 2 episodes per scene
# (seed 7000) at iteration 220 (every: 220), judged against the line's validation at 240.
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
  collision_dist_m: 0.24
  collision_dist_static_m: 0.2
validation: {every: 220, scenarios: [val-*], episodes: 2, seed: 7000}
stages:
  - name: generated-worlds
    world: batched
    batch: 64
    iterations: 6200
    steps_per_iteration: 16384
    generated: {preset: tight, count: 24, seed: 1, refresh_every: 20, mix_share: 0.75,
                mix_presets: [chicane, pinch, static, narrow, occluded, dense]}
