# The 100 M-step run of crowdsteer-cpu in the batched world: the batched recipe
# (crowdsteer-cpu-batched.yaml: PPO with the privileged critic, one epoch over 16,384 samples,
# generated tight corridors and crowds refreshed every 20 iterations) from the weights of its
# one-hour gap run (experiments/gap-run/policy.pt, 2,293,760 env steps from the shipped
# default), for 6,200 iterations (101.6 M env steps). Validation runs in the Drake Diagram on
# val-* with 2 episodes per scene (seed 7000, the gap measurement's seeds) every 100 iterations
# (1.6 M env steps); best.pt is the best validated state.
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
validation: {every: 100, scenarios: [val-*], episodes: 2, seed: 7000}
stages:
  - name: generated-worlds
    world: batched
    batch: 64
    iterations: 6200
    steps_per_iteration: 16384
    generated: {preset: tight, count: 24, seed: 1, refresh_every: 20, mix_preset: crowd,
                mix_share: 0.25}
