# Branch of the 100 M-step run (docs/experiments.md, 2026-12-25, "Branch rule: six frames of
# history from 1840"): the line's config with network.frames 6 in place of the paper's 3. The
# actor's first lidar and depth layers get zero weights for the three older frames
# (networks.expand_frames) and Adam's moments grow alike, so the branch starts as the line's
# policy. Resumed from a copy of the line's state at its iteration 1840; judged against the
# line at 2000 (the rule in the entry).
base: crowdsteer-cpu-100m-std-floor.yaml
network: {frames: 6}
