"""Writes the world SDF files of the shipped scenarios from box lists (run from this folder).

The SDF files are the source the simulator loads; this script only documents how they were laid
out (bounds x0 x1 y0 y1 of every wall and obstacle, in metres) and regenerates them:
``python sdf/worlds/make_worlds.py`` (crowdsteer installed). Walls are 2 m high boxes on a ground
slab (crowdsteer/world/sdf_boxes.py).
"""

from __future__ import annotations

from pathlib import Path

from crowdsteer.world.sdf_boxes import world_sdf

T = 0.2  # wall thickness, m


def walls_around(x0: float, x1: float, y0: float, y1: float) -> list[tuple]:
    """Four walls whose inner faces bound the free rectangle [x0, x1] x [y0, y1]."""
    return [
        (x0 - T, x1 + T, y0 - T, y0),
        (x0 - T, x1 + T, y1, y1 + T),
        (x0 - T, x0, y0, y1),
        (x1, x1 + T, y0, y1),
    ]


# Occluded-Ped's four legs (2 m wide) joined by three sharp turns: bounds of every wall.
OCCLUDED_WALLS = [
    (-1.2, 9.2, -1.2, -1.0),  # south wall of leg A
    (-1.2, -1.0, -1.0, 1.0),  # west end of leg A
    (-1.2, 7.0, 1.0, 1.2),  # north wall of leg A
    (9.0, 9.2, -1.0, 6.0),  # east wall of legs A and B
    (6.8, 7.0, 1.0, 8.2),  # west wall of leg B
    (6.8, 15.0, 8.0, 8.2),  # north wall of leg C
    (9.0, 17.2, 5.8, 6.0),  # south wall of leg C
    (17.0, 17.2, 6.0, 12.2),  # east wall of legs C and D
    (14.8, 15.0, 8.0, 12.2),  # west wall of leg D
    (14.8, 17.2, 12.0, 12.2),  # north end of leg D
]

WORLDS: dict[str, dict] = {
    # Open 16 m square: empty scene, Circle test.
    "open": {"ground": (-9, 9, -9, 9), "boxes": walls_around(-8, 8, -8, 8)},
    # Table 2's static-obstacle scene: one 0.6 m box between start and goal.
    "open_obstacle": {
        "ground": (-9, 9, -9, 9),
        "boxes": walls_around(-8, 8, -8, 8) + [(2.7, 3.3, -0.3, 0.3)],
    },
    # Narrow-Static: 2.4 m corridor, two blocks leave 0.65 m gaps on alternate sides.
    "narrow_static": {
        "ground": (-2, 9, -2, 2),
        "boxes": walls_around(-1, 8, -1.2, 1.2) + [(1.8, 2.2, -1.2, 0.55), (4.3, 4.7, -0.55, 1.2)],
    },
    # Narrow-Ped: 1.4 m corridor, 17 m long.
    "narrow_corridor": {"ground": (-2, 17, -1.5, 1.5), "boxes": walls_around(-1, 16, -0.7, 0.7)},
    # Narrow-Ped: a 2.2 m corridor, 17 m long (two files of walkers leave less than 1.5 m).
    "lane_corridor": {"ground": (-2, 17, -2, 2), "boxes": walls_around(-1, 16, -1.1, 1.1)},
    # Occluded-Ped: 2 m corridor with three sharp turns and three 0.9 m pinch points.
    "occluded": {
        "ground": (-2, 18, -2, 13),
        "boxes": OCCLUDED_WALLS
        + [
            (3.8, 4.2, -1.0, 0.1),  # pinch in leg A: 0.9 m gap at y in [0.1, 1.0]
            (7.9, 9.0, 3.3, 3.7),  # pinch in leg B: 0.9 m gap at x in [7.0, 7.9]
            (11.8, 12.2, 6.0, 7.1),  # pinch in leg C: 0.9 m gap at y in [7.1, 8.0]
        ],
    },
    # Occluded-Ped: the same 2 m corridor and turns, each pinch a 0.2 m pillar mid-corridor that
    # leaves a 0.9 m gap on either side (people pass it keeping right).
    "occluded_pillars": {
        "ground": (-2, 18, -2, 13),
        "boxes": OCCLUDED_WALLS
        + [
            (3.8, 4.2, -0.1, 0.1),  # pillar in leg A: 0.9 m gaps at y in [-1, -0.1], [0.1, 1]
            (7.9, 8.1, 3.3, 3.7),  # pillar in leg B: 0.9 m gaps at x in [7, 7.9], [8.1, 9]
            (11.8, 12.2, 6.9, 7.1),  # pillar in leg C: 0.9 m gaps at y in [6, 6.9], [7.1, 8]
        ],
    },
    # Dense-Ped: 6 m wide corridor, 19 m long.
    "dense_corridor": {"ground": (-2, 19, -4, 4), "boxes": walls_around(-1, 18, -3, 3)},
    # Recorded crowds: a plaza with no walls.
    "plaza": {"ground": (-30, 30, -30, 30), "boxes": []},
    # Training stage 1: one wall between two robots and their goals.
    "train_static": {
        "ground": (-3, 10, -6, 6),
        "boxes": walls_around(-2, 9, -5, 5) + [(2.9, 3.1, -1.5, 1.5)],
    },
    # Training stage 2: an open 14 m room (obstacles are standing and walking people).
    "train_room": {"ground": (-8, 8, -8, 8), "boxes": walls_around(-7, 7, -7, 7)},
    # Training, narrow passages (not the Narrow-Static layout): a 3 m corridor, 20 m long, cut
    # by six 0.4 m partitions, each with one gap of 0.7-1.0 m against a wall or mid-corridor.
    "train_gaps": {
        "ground": (-2, 21, -2.5, 2.5),
        "boxes": walls_around(-1, 20, -1.5, 1.5)
        + [
            (1.8, 2.2, -1.5, 0.8),  # gap y in [0.8, 1.5]: 0.70 m, north wall
            (4.8, 5.2, -0.6, 1.5),  # gap y in [-1.5, -0.6]: 0.90 m, south wall
            (7.8, 8.2, -1.5, -0.4),  # gap y in [-0.4, 0.35]: 0.75 m, middle
            (7.8, 8.2, 0.35, 1.5),
            (10.8, 11.2, -1.5, 0.5),  # gap y in [0.5, 1.5]: 1.00 m, north wall
            (13.8, 14.2, -0.8, 1.5),  # gap y in [-1.5, -0.8]: 0.70 m, south wall
            (16.8, 17.2, -1.5, 0.0),  # gap y in [0.0, 0.8]: 0.80 m, off-centre
            (16.8, 17.2, 0.8, 1.5),
        ],
    },
    # Training crowds (the teacher's scene, 2026-12-15): a 4.5 m corridor, 22 m long; narrower and
    # longer than Dense-Ped's 6 m x 19 m, walkers scattered rather than in ranks.
    "train_crowd": {"ground": (-2, 22, -3.25, 3.25), "boxes": walls_around(-1, 21, -2.25, 2.25)},
    # Training stage 3: a 2.5 m corridor with two sharp turns (not the test layout).
    "train_corridor": {
        "ground": (-2, 14, -2, 12),
        "boxes": [
            (-1.2, 11.45, -1.45, -1.25),
            (-1.2, -1.0, -1.25, 1.25),
            (-1.2, 8.75, 1.25, 1.45),
            (11.25, 11.45, -1.25, 11.2),
            (8.55, 8.75, 1.25, 8.75),
            (-1.2, 8.75, 8.55, 8.75),
            (-1.2, 11.45, 11.05, 11.25),
            (-1.2, -1.0, 8.75, 11.05),
        ],
    },
}


def main() -> None:
    here = Path(__file__).resolve().parent
    for name, spec in WORLDS.items():
        (here / f"{name}.sdf").write_text(world_sdf(name, spec["ground"], spec["boxes"]))


if __name__ == "__main__":
    main()
