# Branch of the 100 M-step run (docs/experiments.md, 2026-12-21, "Branch rule: episodes carried
# across iterations"): crowdsteer-cpu-100m-campaign-start-lr1e-4.yaml with carry_episodes: true
# (the batched world's episodes still running at an iteration's end go on in the next one
# instead of every slot restarting after 256 control steps, 25.6 s), resumed from a copy of that
# line's state at its iteration 290. Validation in the Drake Diagram on val-* with 2 episodes per
# scene (seed 7000) at 320, judged against the line's validation at 320: 0.500 against 0.375
# (17 / 5 paired, p = 0.017). Adopted as the 100 M-step run's line at its iteration 320
# (docs/experiments.md, 2026-12-21); validation every 80 iterations as before. Run from
# scratch it is the line's recipe with carried episodes from the start (the line's own
# iterations 0-289 restarted every slot each iteration).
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
    carry_episodes: true
    iterations: 6200
    steps_per_iteration: 16384
    generated: {preset: tight, count: 24, seed: 1, refresh_every: 20, mix_preset: crowd,
                mix_share: 0.25}
