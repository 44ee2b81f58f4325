# The multi-hour training campaign for crowdsteer-cpu (started 2026-12-16; progress in
# docs/training-log.md, resumable state in experiments/campaign/crowdsteer-cpu-campaign/):
#   crowdsteer train --config crowdsteer-cpu-campaign --out experiments/campaign/crowdsteer-cpu-campaign --resume
# Recipe:
# - Worlds: procedurally generated scenes (crowdsteer/world/procgen.py, preset "train": corridors and
#   rooms 1.2-6 m wide, 0-3 turns, junctions, pinch points, boxes, standing people, six crowd
#   patterns at 0.5-1.5 m/s), 24 per block, a new block of 24 seeds every 25 iterations (every
#   10 from iteration 460); from iteration 300 preset "tight" (gaps from 0.65 m, chicanes), from
#   iteration 510 with a quarter of each block from preset "crowd" (denser walkers), from
#   iterations 850-1000 preset "tight-near" (obstacles from 1.5 m ahead of the start, gaps
#   0.65-1.0 m) in place of "tight": dropped, the run went back to its iteration-850 state with
#   "tight" (see below). No Table 1 or validation layout is used.
# - Warm start: cloning the teacher (crowdsteer/learn/teacher.py) on the first block. The teacher plans
#   only against walkers the lidar sees now (so labels rest on what a student can sense), and
#   breaks left/right ties toward the turn it has started (labels that flip sides from one step
#   to the next average to a head-on course). It keeps 15 cm from walkers (8 cm from the
#   second start at iteration 850, with r_c at 0.24 m from them, see below) and (up to
#   iteration 300; 3 cm since, with r_c at 0.2 m from walls) 13 cm from walls:
#   PPO episodes end where the paper's r_c fires (robot centre within 0.3 m of a surface, i.e.
#   12 cm of clearance), so labels closer than that would steer the student into terminations.
#   (The run's first 5 iterations and its warm start were labelled with 5 cm / 1 cm; in those
#   iterations every PPO episode ended at r_c. See docs/training-log.md.)
# - PPO with the paper's reward and adaptive-KL objective plus online teacher labels on every
#   third step of the states the policy itself visits (DAgger inside PPO), weighted 2.0 and
#   decaying by 0.997 per iteration up to iteration 445 (constant 2.0 since), the imitation
#   minibatches drawn from the last 30,000 labels (60,000 since iteration 445; a bounded DAgger
#   aggregate, ~1.8 GB per 30,000; from iteration 20 on, before that from the current batch
#   only). Imitation in pre-squash space: the teacher's many v = v_max labels no longer
#   saturate the sigmoid.
# - After cloning: log-std -1.6 (w spread ~20% of its range, was -1.0, ~37%) and 3 critic-only
#   iterations so the first policy steps follow a fitted value.
# - Model selection: the validation suite (val-*, seed 7000) every 20 iterations with 2 episodes
#   per scene up to iteration 100; from iteration 105 every 25 iterations (at the end of each
#   block of generated scenes) with 4 episodes per scene, since one 24-episode validation differs
#   from the next by several episodes; from iteration 450 every 50 with 8 per scene (120
#   episodes). The best mean success is kept as checkpoints/best.pt.
# - From iteration 105 the critic is the privileged MLP (ppo.critic: privileged: the goal and the
#   nearest walkers' true positions and velocities; the actor keeps the paper's observation):
#   the actor is kept, the critic and the optimizer start fresh, and 3 critic-only iterations
#   (pretrain.value_iterations) fit it before the actor moves. Up to iteration 104 the critic was
#   the paper's (a second copy of the sensor network).
method: crowdsteer-cpu
seed: 20261216
workers: 2
backend: local
# 10 from iteration 510 (was 5): each checkpoint also writes the label buffer (up to 3.6 GB),
# 11-23 s per save.
checkpoint_every: 10
pretrain:
  steps: 24000
  epochs: 10
  lr: 0.001
  minibatch: 256
  action_noise: 0.1
  expert: teacher
  # 0.08 from iteration 850 of the second start (was 0.15): with 15 cm the labeller, and the
  # privileged teacher too, collides in 7-8 of 8 val-narrow-0/-2 episodes (every course in a
  # narrow corridor with robot-blind walkers breaks 15 cm, so every plan counts as a hit); with
  # 8 cm it solves 26 of the 36 validation walker episodes (18 with 15 cm). r_c for walkers
  # moved with it (reward.collision_dist_m below). docs/experiments.md, 2026-12-17.
  teacher_margin_m: 0.08
  # 0.03 from iteration 300 (was 0.13): with 13 cm the labeller times out in every 0.65 m gap
  # (0.65 - 2 x (0.177 + 0.13) leaves 3.6 cm); with 3 cm it solves val-static 12/12 (9/12).
  # The static r_c distance below moved with it, so labelled paths no longer end at r_c.
  teacher_wall_margin_m: 0.03
  # Tried and dropped: labels from the privileged teacher (false) for iterations 250-300, after
  # the student had matched this sensed-only labeller on validation (0.44, iterations 150-225).
  # Validation fell to 0.23 (iteration 275) and 0.08 (300); the run went back to the committed
  # iteration-250 state with sensed-only labels and an empty label buffer. The branch's records:
  # experiments/campaign/crowdsteer-cpu-campaign/branches/privileged-labels-250-300/.
  teacher_sensed_only: true
  # Tried and dropped: labels from the constant-velocity labeller (true) for iterations
  # 1600-1700 of the second start, the seen walkers extrapolated at their current velocity
  # instead of the crowd model's forecast of their routes. The walker validation categories fell
  # from 23 to 22 and 12 of 72 (1650, 1700) and the label loss was no lower; the run went back
  # to the committed iteration-1600 state with its label buffer. The branch's records:
  # experiments/campaign/crowdsteer-cpu-campaign/branches/constant-velocity-labels-1600-1700/.
  teacher_constant_velocity: false
  teacher_turn_change_weight: 0.05
  # 1.0 from iteration 950 of the second start (was 0.0): a keep-right cost per walker passed
  # on the left. Students turn the other way from their labels on 18-35% of val-narrow turning
  # steps (left/right averaging); with 8 cm the labeller solves 27 of the 36 validation walker
  # episodes keeping right (26 without). The label buffer restarted empty at 950 as well.
  teacher_pass_side_weight: 1.0
  # 0.2 from iteration 1050 of the second start (was 0.0; keep-right kept): validation read
  # 0.44 / 0.40 / 0.42 at 950 / 1000 / 1050 with keep-right labels alone, walker categories
  # flat, and the student's misses in val-pinch are v labels jumping from step to step; at 0.2
  # the labeller's v jumps are a third and it solves 32/36 walker-free and 28/36 walker
  # validation episodes (30 and 26 without; measured before keep-right). docs/experiments.md,
  # 2026-12-17.
  teacher_v_change_weight: 0.2
  log_std: -1.6
  value_iterations: 3
ppo:
  objective: kl
  epochs: 4
  minibatch: 256
  # 0.00015 from iteration 700 (was 0.0003), with kl_target 0.025 (was 0.05): the policy's
  # own churn is the largest noise left (plain weights swung 0.41 -> 0.28 -> 0.40 over 550-650
  # with no recipe change, their moving average holds 0.475-0.49), so the steps are halved.
  lr: 0.00015
  entropy_coef: 0.0
  label_every: 3
  label_coef: 2.0
  # 1.0 from iteration 445 (was 0.997, weight 0.53 by then): the student still lagged its
  # labeller by ~15 of 60 validation episodes while its label loss sat at 0.41-0.49 since
  # iteration 100; fitting the buffer offline lowers the held-out loss (0.46 -> 0.40 in 8
  # epochs), so the imitation term gets its full weight back and a buffer twice as large.
  # 0.99 per iteration from iteration 1910 of the second start (1.0 before; label_decay_from
  # below), with advantage_coef 1.0: the issue's last lead, PPO with the paper's reward from the
  # student, its label term decaying (weight 2.0 -> 0.81 at 2000, 0.49 at 2050). A branch
  # judged by the rule in docs/experiments.md, 2026-12-20.
  label_decay: 0.99
  label_decay_from: 1910
  # 90000 from iteration 1330 of the second start (was 60000), with label_near_walker_m below:
  # about twice the labels per iteration, so the buffer still spans ~30 iterations (~44).
  label_buffer: 90000
  # 2.0 from iteration 1350 of the second start (5.0 over 1330-1349, 0.0 (off) before): every
  # step with a walker's centre within 2 m of the robot's is labelled, not only every third.
  # The walker categories held 19-22 of 72 validation episodes over 1100-1300 with and without
  # keyframe weights while the labeller solves ~27 of 36; every walker miss is a collision with
  # a walker, and in its last 2 s the student parts from its labels (faster than they ask, the
  # other way on 21-57% of its turns). At 5 m 75-83% of the steps got a label (a walker is
  # within 5 m on 86% of the steps of the generated worlds, within 2 m on 52%) and iterations
  # took ~30% longer; at 2 m ~two thirds do, and the share of buffer labels near walkers goes
  # from 0.52 to ~0.76. docs/experiments.md, 2026-12-17.
  label_near_walker_m: 2.0
  # From iteration 45 (was the default 0.015): the adaptive-KL trust region held every
  # iteration's change at the target while the label loss fell only 0.60 -> 0.57 in 20
  # iterations; a wider one (0.05) lets the imitation term move the policy faster. 0.025 from
  # iteration 700, with the lr above.
  kl_target: 0.025
  bc_space: presquash
  # 4.0 from iteration 1100 of the second start (was 0.0; v-change and keep-right labels kept):
  # fitted to its label buffer, the student agrees in sign with 98% of the full-turn labels
  # that continue its current turn but with 16-24% of those that reverse it (13% of full-turn
  # labels, 77% of its full-turn disagreements): it copies its velocity input. Fine-tuned
  # offline on the buffer (400 steps), keyframe weights 4 raise held-out reversal agreement
  # 0.24 -> 0.40 (0.27 unweighted) at 0.96 on continuing turns (0.99); overall full-turn
  # agreement is unchanged (0.87), so it is a bet on the reversals. docs/experiments.md,
  # 2026-12-17. Back to 0.0 from iteration 1250, by the rule fixed before its validations:
  # the walker categories (narrow, occluded, dense) held 22, 19, 20 of 72 at 1150, 1200, 1250
  # (22 at 1100, before it), training goal rate 0.12-0.16 per 50 iterations (0.21 before),
  # while the student's online reversal agreement rose to 0.33-0.38.
  label_keyframe_weight: 0.0
  # 0.0 from iteration 1470 of the second start (was the default 1.0): PPO's reward term off
  # for the actor, which then moves only by its labels inside the KL trust region (the critic
  # still fits the returns). Eleven validations over 900-1450 sat in one band (58-74 of 144)
  # across six label and weighting changes; near walkers the student drives faster than its
  # labels and turns the other way on 21-57% of its turns. This tests whether the reward term
  # (progress pays for speed) is what pulls it off its labels. docs/experiments.md, 2026-12-18.
  # 1.0 again from iteration 1910, with the label term decaying (label_decay above).
  advantage_coef: 1.0
  # 0.5 from iteration 1660 of the second start (was 0.0, off): a linear head on the actor's
  # features regresses the nearby agents' true states, which the label buffer keeps with each
  # label, so that the sensor branches are trained to carry them (the head never acts). A bet
  # against the offline reading (the head fitted the labels worse; a student that knows the
  # walkers' states fits them hardly better), judged by the rule in docs/experiments.md,
  # 2026-12-18.
  aux_walker_coef: 0.5
  # 2 from iteration 1800 of the second start (was 0, off): the actor's w is one of two
  # candidate turn rates with logits, fitted by multiple-choice imitation (the candidate nearest
  # a label takes it, the logits learn which wins), so labels that pass like walkers on either
  # side are not averaged into a weak turn; started from the mean head's w. A branch judged by
  # the rule in docs/experiments.md, 2026-12-19.
  turn_modes: 2
  critic: privileged
# From iteration 300 r_c fires 0.2 m from walls and boxes (2.3 cm of clearance for a Turtlebot)
# and keeps the paper's 0.3 m for walkers and other robots: the paper's 0.3 m leaves a centred
# Turtlebot 2.5 cm of slack in a 0.65 m gap, so PPO episodes ended at r_c in nearly every tight
# gap. Evaluation counts contact as collision either way.
# From iteration 850 of the second start r_c fires 0.24 m from walkers and other robots (6.3 cm of
# clearance, under the labeller's 8 cm; the paper's 0.3 m is 12 cm, inside the labeller's paths
# past walkers in narrow corridors).
reward:
  collision_dist_m: 0.24
  collision_dist_static_m: 0.2
# val-* has five categories from iteration 300 (val-chicane added; 60 episodes); best.pt is
# chosen among validations over the same categories.
# From iteration 450: 8 episodes per scene every 50 iterations (was 4 every 25; same cost per
# iteration): successive 60-episode points differed by up to 6 episodes with no recipe change.
# From iteration 620: validation (and best.pt) evaluates a moving average of the weights
# (decay 0.97 per iteration, ~33 iterations): successive points swung by 16 of 120 episodes
# (550 0.408, 600 0.275), and the plain mean of the weights at 550, 560, 580 and 610 scored
# 0.483 (58/120), above every single point so far.
# From iteration 850 val-* has six categories (val-pinch added: static passages under 0.7 m
# from 1.5 m ahead; 144 episodes); best.pt is chosen among the 18-scene validations from then.
# From iteration 1560 of the second start: 8 scenes per category (48; the 18 before plus
# generator seeds 1000003-1000007 of the same presets) with 3 episodes each (was 8 on 18 scenes;
# the same ~144 episodes): the episodes of one scene end alike, so the 18-scene suite resolved
# differences of ~10 episodes; best.pt is chosen among the 48-scene validations from then (the
# average at 1550, best of the 18-scene ones at 0.549, is kept as checkpoints/avg-1550.pt).
validation: {every: 50, scenarios: [val-*], episodes: 3, seed: 7000, average: 0.97}
stages:
  - name: generated-worlds
    # 2500 from iteration 1330 (was 1500): the gate is not met on validation.
    iterations: 2500
    steps_per_iteration: 4096
    # preset tight from iteration 300 (was train): gaps from 0.65 m and chicanes on a quarter
    # of the legs up to 3.2 m wide. From iteration 460 a new block every 10 iterations (was 25;
    # blocks 46 on, generator seeds from 1104, none used before): fitting the actor to its label
    # buffer lowers the loss on the labels it fits (0.37 -> 0.32) but hardly on the newest ones
    # (0.493 -> 0.487), so the labels need more worlds rather than more fitting.
    # From iteration 510 the last 6 of each block's 24 worlds are preset crowd (the train
    # layouts 3-5 m wide with 3-6 groups: a median of 7.7 people per 10 m of route, against
    # 3.9 in tight (both on generator seeds 3000-3015; 2.5 in the campaign's blocks 46-49) and
    # 7-12 in the dense validation scenes, none of whose layouts it copies);
    # walker categories had not moved on validation while the walker-free ones did.
    # From iteration 850 preset tight-near (was tight): the first leg's obstacles from 1.5 m
    # ahead of the start (every other preset keeps 3 m) and gaps of 0.65-1.0 m (0.65-1.2):
    # the moving average at 800 collided at the first gap of most val-pinch episodes, turning
    # the right way but too late (docs/experiments.md, 2026-12-17). Dropped at 1000: validation
    # fell 0.46 -> 0.39 and val-pinch stayed at 7-8 of 24; the run went back to its 850 state
    # with preset tight (records of the dropped line: branches/tight-near-850-1000/).
    generated: {preset: tight, count: 24, seed: 0, refresh_every: 10, mix_preset: crowd,
                mix_share: 0.25}
