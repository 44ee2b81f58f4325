"""The Table 1 test scenes are frozen: the episodes of seeds 1000-1029 are pinned by a hash.

A change to a test scene (its file, its world's walls or the sampler) changes these hashes; it
has to be a deliberate act, made before any learned policy is evaluated on the changed scene,
and recorded in docs/experiments.md. Update a hash only together with such a record.
"""

import hashlib

import numpy as np
import pytest

from crowdsteer.world.builder import build_world
from crowdsteer.world.scenario import load_scenario

SEEDS = range(1000, 1030)  # the Table 1 episodes: --episodes 30 --seed 1000

PINNED = {  # frozen 2026-12-16 (docs/experiments.md: "Table 1 scenes rebuilt and calibrated")
    "narrow-static": "f77bddadad2af9ba00ad0645b6493e76aa1d2ccbed9b7cb030f385aed90bcc78",
    "narrow-ped": "235c4cff25998fd8eb9d9ec48ded8cf229cb90aedbf85c03812524a481f647a2",
    "occluded-ped": "3f7c31a362ffa0d4edb545a516f716f6330cf7470739e49dec640fd668abdff3",
    "dense-ped": "21f7198f623c104c626e4722e7919006a9066f96e7d6817fc683392388871a16",
}


def episode_digest(name: str, seeds=SEEDS) -> str:
    """SHA-256 over the world's walls and every sampled start, goal, waypoint, spawn, route,
    speed, start time, pairing and awareness flag of ``seeds`` (rounded to 1e-6 m, s, m/s)."""
    scenario = load_scenario(name)
    world = build_world(scenario, lidar=False, depth=False)
    h = hashlib.sha256()
    h.update(scenario.world.read_bytes())
    for a in world.static_map:  # rows in a fixed order (SceneGraph's is not)
        a = np.round(a, 6) + 0.0
        h.update(a[np.lexsort(a.T[::-1])].tobytes())
    for seed in seeds:
        ep = world.sample(seed)
        p = ep.pedestrians
        parts = [ep.robot_poses, *ep.targets, p.start, p.routes, p.route_len, p.speed,
                 p.robot_aware, p.group, p.end_mode, p.start_time_s]  # fmt: skip
        for a in parts:
            h.update((np.round(np.asarray(a, float), 6) + 0.0).tobytes())  # + 0.0: no -0.0
    return h.hexdigest()


@pytest.mark.parametrize("name", sorted(PINNED))
def test_table1_episodes_are_pinned(name):
    assert episode_digest(name) == PINNED[name], (
        f"the sampled episodes of test scene '{name}' changed: a test scene may change only "
        "deliberately, before learned policies are evaluated on it (see this file's docstring)"
    )


def test_digest_sees_a_changed_episode():
    # The hash covers what it claims: one seed more or less gives another digest.
    assert episode_digest("narrow-static", range(1000, 1002)) != episode_digest(
        "narrow-static", range(1000, 1003)
    )
