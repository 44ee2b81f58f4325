# Branch of the 100 M-step run (docs/experiments.md, 2026-12-25, "Branch rule: a quarter of the
# training scenes from the ranks preset"): the line's config with six of every block's 24 scenes
# drawn from the "ranks" preset (oncoming robot-blind ranks in straight 4-6 m corridors) in place
# of six "tight" ones; the six "crowd" scenes stay. Resumed from a copy of the line's packed state
# at its iteration 1565; judged against the line at 1680 (the rule in the entry).
base: crowdsteer-cpu-100m-std-floor.yaml
stages:
  - name: generated-worlds
    world: batched
    batch: 64
    carry_episodes: true
    iterations: 6200
    steps_per_iteration: 16384
    generated: {preset: tight, count: 24, seed: 1, refresh_every: 20,
                mix_presets: [crowd, ranks], mix_share: 0.5}
