# crowdsteer-cpu fine-tuned by imitation of the privileged space-time teacher (crowdsteer/teacher.py,
# `expert: teacher`): it starts from the shipped default (models/crowdsteer-cpu.pt, DWA cloning +
# DAgger), then clones the teacher's labels (DART noise 0.1) and runs DAgger rounds with the
# teacher as the expert, on the default's training scenes plus train-crowd (walkers scattered in
# a 4.5 m corridor; not a test layout). Warm start only: run with `--stop-after 0`.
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
  - {name: crowd, scenarios: [train-crowd, train-obstacles, train-corridor, train-gaps-a], iterations: 12, steps_per_iteration: 2048}
