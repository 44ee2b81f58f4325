# crowdsteer-cpu fine-tuned by imitation of the privileged space-time teacher (crowdsteer/learn/teacher.py,
# `expert: teacher`): it starts from the shipped default (models/crowdsteer-cpu.pt, DWA cloning +
# DAgger), then clones the teacher's labels (DART noise 0.1) and runs DAgger rounds with the
# teacher as the expert, on the default's training scenes plus train-crowd (walkers scattered in
# a 4.5 m corridor; not a test layout). Warm start only: run with `--stop-after 0`.
# Measured (2026-12-15, 22 min on 2 cores): goal rate of the executed mix per round 0.98 (teacher +
# noise) / 0.66 / 0.46 / 0.22. Validation (`crowdsteer evaluate --methods policy:RUN/checkpoints/
# pretrained.pt --scenarios train-static-random,train-gaps-a,train-gaps-b,train-obstacles,
# train-corridor,train-crowd --episodes 16 --seed 7000`): 0.53 / 0.50 / 0.38 / 0.25 / 0.31 / 0.00
# (the default: 0.44 / 0.25 / 0.81 / 0.25 / 0.00 / 0.00). Table 1 (30 episodes, seed 1000):
# 0.17 / 0.00 / 0.00 / 0.07, against the default's 1.00 / 0.00 / 0.00 / 0.17: not shipped.
method: crowdsteer-cpu
seed: 0
workers: 2
backend: local
checkpoint_every: 2
init_checkpoint: models/crowdsteer-cpu.pt
pretrain:
  expert: teacher
  steps: 12000
  epochs: 10
  action_noise: 0.1
  scenarios: [train-static-random, train-gaps-a, train-gaps-b, train-obstacles, train-corridor, train-crowd]
  dagger_rounds: 3
  dagger_steps: 6000
  dagger_epochs: 6
  dagger_beta: 0.5
ppo: {objective: kl, epochs: 4, minibatch: 256, lr: 0.0003, entropy_coef: 0.0}
stages:
  - {name: crowd, scenarios: [train-crowd, train-obstacles, train-corridor, train-gaps-a], iterations: 12, steps_per_iteration: 2048, world: drake}
