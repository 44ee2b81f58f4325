# Branch of the 100 M-step run (docs/experiments.md, 2026-12-21, "Branch rule: the campaign's
# cloned start at a third of the learning rate"): crowdsteer-cpu-100m-campaign-start.yaml with
# ppo.lr 1e-4 instead of 3e-4. From the campaign's average at 1550 (log-std of v / w -2.28 /
# -2.11, a policy ~2x narrower than the 100 M-step run's) the first branch's updates moved the
# policy by a median KL of 0.035 per iteration (clip fraction 0.22) against the main line's
# 0.006 (0.065), and its validation fell from its start's. Validation in the Drake Diagram on
# val-* with 2 episodes per scene (seed 7000) every 80 iterations (1.3 M env steps), so that the
# revert check its rule sets at 160 is a validation; the run validated every 60 up to its
# iteration 60, where the branch was judged (recorded in its checkpoint's config_changes).
# Adopted as the 100 M-step run's line at its iteration 60 (validation 0.594 against the former
# line's 0.271 at its 500; docs/experiments.md, 2026-12-21); 6,200 iterations are planned
# from here as before.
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
validation: {every: 80, scenarios: [val-*], episodes: 2, seed: 7000}
stages:
  - name: generated-worlds
    world: batched
    batch: 64
    iterations: 6200
    steps_per_iteration: 16384
    generated: {preset: tight, count: 24, seed: 1, refresh_every: 20, mix_preset: crowd,
                mix_share: 0.25}
