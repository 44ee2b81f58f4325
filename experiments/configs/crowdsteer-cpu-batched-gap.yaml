# The sim-to-sim gap run (docs/experiments.md, 2026-12-20): the recipe of crowdsteer-cpu-batched
# (PPO with the privileged critic, rollouts in the batched world, generated corridors and crowds,
# from the shipped default's weights) without validation during training: the run is judged
# after it, on the val-* suite in both worlds with the same seeds.
method: crowdsteer-cpu
seed: 20261220
workers: 2
backend: local
checkpoint_every: 5
init_checkpoint: models/crowdsteer-cpu.pt
network: {critic: privileged}
ppo:
  objective: clip
  clip: 0.2
  epochs: 1
  minibatch: 1024
  lr: 0.0003
  entropy_coef: 0.0
reward:
  collision_dist_m: 0.24
  collision_dist_static_m: 0.2
validation: {every: 0}
stages:
  - name: generated-worlds
    world: batched
    batch: 64
    iterations: 6000
    steps_per_iteration: 16384
    generated: {preset: tight, count: 24, seed: 0, refresh_every: 20, mix_preset: crowd,
                mix_share: 0.25}
