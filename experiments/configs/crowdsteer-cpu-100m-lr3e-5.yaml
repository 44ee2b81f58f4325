# Branch of the 100 M-step run (docs/experiments.md, 2026-12-25, "Branch rule: a third of the
# learning rate from 1565"): the line's config with ppo.lr 3e-5 in place of 1e-4, resumed from a
# copy of the line's packed state at its iteration 1565 (commit 1f15e5b), and validated at 1840
# only (every: 920), where it is judged against the line's validation at 1840 (the rule in the
# entry). Run only if the line's validation at 1840 meets the fall rule of the entry "Plan: the
# line's fall at 1600-1760".
base: crowdsteer-cpu-100m-std-floor.yaml
ppo: {lr: 0.00003}
validation: {every: 920}
