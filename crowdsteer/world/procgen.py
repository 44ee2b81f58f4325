"""Procedural scenes for training and validation: seeded, typed generation of worlds and crowds.

A scene is a Manhattan route of 1-4 corridor legs (0-3 sharp turns), 1.2-6 m wide, some legs
widened into rooms, with side branches (T- and X-junctions whose corners hide walkers), pinch
points (a partition or a mid-corridor pillar leaving 0.7-1.2 m gaps), chicanes (2-3 deep
partitions leaving gaps at alternate walls; presets ``chicane``, ``pinch``, ``tight`` and
``tight-near``, the last two with gaps from 0.65 m), boxes and standing people (the first leg
kept clear for 3 m ahead of the start, 1.5 m in ``pinch`` and ``tight-near``), and a crowd
drawn from patterns: oncoming ranks, single files keeping to one side, pairs, cross flows out
of the branches, overtaking walkers and scattered walkers, at 0.5-1.5 m/s, robot-blind unless
a configurable share of groups is robot-aware. The same seed gives the same scene; no layout of
the Table 1 scenes is copied (their corridors have fixed widths and turn sequences, these are
drawn).

Frames: world frame W, metres. The robot starts at the origin facing +x; the walls are the
boundary band of the union of the route's rectangles (0.2 m thick), decomposed into boxes.

    python -m crowdsteer.world.procgen --preset train --seed 0 --count 4 --out scenes/

The validation suite (crowdsteer/scenarios/val-*.yaml, worlds in sdf/worlds/) was written with
``--preset P --seed 1000000 --count 8 --prefix val-P --out crowdsteer/scenarios
--worlds sdf/worlds`` for each preset but the training ones (``train``, ``tight``, ``tight-near``,
``crowd``); val-chicane since 2026-12-16, val-pinch since 2026-12-17, scenes 3-7 of every
category (``--count 8``; the first three are the earlier ones, unchanged) since 2026-12-18.
A held-out family outside ``val-*``, val2-ranks-0..7 (preset ``ranks``, same seeds, ``--prefix
val2-ranks``), since 2026-12-25: it is evaluated beside validation, never in it, so that the
``val-*`` curve stays comparable across the run.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np
import yaml

from crowdsteer.world.procgen_crowds import CrowdPatterns
from crowdsteer.world.procgen_route import Leg, r3
from crowdsteer.world.sdf_boxes import world_sdf

CELL_M = 0.1  # raster of the free space the walls are cut from
WALL_M = 0.2
PATTERNS = ("rank", "file", "pairs", "cross", "overtake", "scatter")


@dataclass(frozen=True)
class GenConfig:
    """Ranges the generator draws from (inclusive, uniform)."""

    width_m: tuple[float, float] = (1.2, 6.0)
    leg_length_m: tuple[float, float] = (5.0, 12.0)
    turns: tuple[int, int] = (0, 3)
    room_prob: float = 0.15  # a leg is a room (widened to 5-8 m)
    branch_prob: float = 0.5  # a leg gets a side branch (T) or two (X)
    pinch_prob: float = 0.4
    pinch_gap_m: tuple[float, float] = (0.7, 1.2)
    chicane_prob: float = 0.0  # a leg up to 3.2 m wide gets 2-3 partitions on alternate sides
    # Where the first leg's pinches, chicanes and boxes may begin (m ahead of the start). The
    # robot starts at rest: an obstacle close ahead asks it to turn before it gains speed.
    start_clear_m: float = 3.0
    # Obstacles are dropped (last first) until the least passage space, on a 5 cm grid that
    # reads a 0.65 m gap as 0.60-0.65 m, is at least this (a Turtlebot is 0.354 m across).
    min_passage_m: float = 0.65
    boxes: tuple[int, int] = (0, 2)
    standing: tuple[int, int] = (0, 3)
    groups: tuple[int, int] = (1, 4)
    speed_m_s: tuple[float, float] = (0.5, 1.5)
    robot_aware_share: float = 0.0  # probability that a group yields to the robot
    # Least distance (m, along the corridor) between the spawn rows of two oncoming ranks; 0
    # leaves them unchecked (every preset before "ranks", whose scenes stay as they were).
    rank_gap_m: float = 0.0
    patterns: tuple[str, ...] = PATTERNS

    def __post_init__(self) -> None:
        unknown = set(self.patterns) - set(PATTERNS)
        if unknown:
            raise ValueError(f"GenConfig.patterns: unknown {sorted(unknown)}; known: {PATTERNS}")
        for name in ("width_m", "leg_length_m", "turns", "pinch_gap_m", "boxes", "standing",
                     "groups", "speed_m_s"):  # fmt: skip
            lo, hi = getattr(self, name)
            if lo > hi or lo < 0:
                raise ValueError(f"GenConfig.{name}: range ({lo}, {hi}) out of order or < 0")
        if not 1.0 <= self.start_clear_m <= 5.0:
            raise ValueError(f"GenConfig.start_clear_m: {self.start_clear_m} not in [1, 5] m")
        if self.pinch_gap_m[0] < 0.6:
            raise ValueError("GenConfig.pinch_gap_m: gaps under 0.6 m stop a Turtlebot")
        if not 0.6 <= self.min_passage_m <= self.pinch_gap_m[0]:
            msg = f"{self.min_passage_m} not in [0.6 m, the narrowest pinch gap]"
            raise ValueError(f"GenConfig.min_passage_m: {msg}")
        if self.rank_gap_m < 0.0:
            raise ValueError(f"GenConfig.rank_gap_m: {self.rank_gap_m} < 0")
        for name in ("robot_aware_share", "chicane_prob", "pinch_prob", "room_prob",
                     "branch_prob"):  # fmt: skip
            if not 0.0 <= getattr(self, name) <= 1.0:
                raise ValueError(f"GenConfig.{name}: must be in [0, 1]")


# Validation categories, after the kinds of test scene (never their layouts). Validation scenes
# use generator seeds from VALIDATION_SEED up; training draws below it.
VALIDATION_SEED = 1_000_000
PRESETS: dict[str, GenConfig] = {
    "train": GenConfig(),
    "narrow": GenConfig(width_m=(1.6, 2.6), turns=(0, 1), room_prob=0.0, branch_prob=0.0,
                        pinch_prob=0.0, boxes=(0, 0), standing=(0, 0), groups=(2, 3),
                        patterns=("file", "pairs")),
    "occluded": GenConfig(width_m=(1.8, 2.6), turns=(2, 3), room_prob=0.0, branch_prob=0.8,
                          pinch_prob=0.7, groups=(2, 4), patterns=("file", "cross", "scatter")),
    "dense": GenConfig(width_m=(4.5, 6.0), leg_length_m=(12.0, 16.0), turns=(0, 0),
                       room_prob=0.0, branch_prob=0.0,
                       pinch_prob=0.0, boxes=(0, 0), groups=(3, 5),
                       patterns=("rank", "pairs", "scatter", "overtake")),
    "static": GenConfig(width_m=(2.0, 3.0), turns=(0, 1), branch_prob=0.0, pinch_prob=1.0,
                        pinch_gap_m=(0.65, 0.8), boxes=(1, 3), standing=(0, 0), groups=(0, 0)),
    # Chicanes: deep partitions on alternate sides, so the robot must cross the corridor
    # between tight gaps (added 2026-12-16: thin single partitions did not predict it).
    "chicane": GenConfig(width_m=(1.8, 3.0), turns=(0, 1), room_prob=0.0, branch_prob=0.0,
                         pinch_prob=0.0, chicane_prob=1.0, pinch_gap_m=(0.7, 0.85), boxes=(0, 1),
                         standing=(0, 0), groups=(0, 0)),
    # Static passages under 0.7 m (the LPS the paper gives its narrow static test), with the
    # first obstacle from 1.5 m ahead of the start, so the robot turns before it gains speed:
    # chicanes of 2-3 partitions and a box (added 2026-12-17: val-static's gaps of
    # 0.65-0.8 m lie 3 m or more ahead and mostly mid-corridor, val-chicane's are 0.7-0.85 m).
    "pinch": GenConfig(width_m=(1.6, 3.0), turns=(0, 1), room_prob=0.0, branch_prob=0.0,
                       pinch_prob=0.0, chicane_prob=1.0, pinch_gap_m=(0.65, 0.7),
                       start_clear_m=1.5, min_passage_m=0.6, boxes=(0, 1), standing=(0, 0),
                       groups=(0, 0)),
    # Training with gaps from 0.65 m and chicanes on a quarter of the legs (campaign, from
    # iteration 300).
    "tight": GenConfig(pinch_gap_m=(0.65, 1.2), chicane_prob=0.25),
    # "tight" with the first leg's obstacles from 1.5 m ahead and gaps of 0.65-1.0 m (campaign,
    # from iteration 850).
    "tight-near": GenConfig(pinch_gap_m=(0.65, 1.0), chicane_prob=0.25, start_clear_m=1.5),
    # Training crowds: the "train" layouts at 3-5 m wide with 3-6 groups (train: 1-4), every
    # pattern; a median of 7.7 people per 10 m of route, against 3.9 for "tight" and 7-12 in the
    # dense validation scenes (the campaign mixes it into its blocks from iteration 510).
    "crowd": GenConfig(width_m=(3.0, 5.0), turns=(0, 2), pinch_prob=0.2, groups=(3, 6)),
    # Oncoming ranks: a straight 4-6 m corridor, 4-6 groups drawn three times in six from
    # ``rank`` (a robot-blind row across the corridor, up to six people 0.8-1.0 m apart) and
    # the rest pairs, overtaking and scattered walkers (added 2026-12-25: "dense" draws ~1 rank a
    # scene, and a robot that crosses val-dense at speed fails crowds of several ranks).
    "ranks": GenConfig(width_m=(4.0, 6.0), leg_length_m=(14.0, 18.0), turns=(0, 0),
                       room_prob=0.0, branch_prob=0.0, pinch_prob=0.0, boxes=(0, 0),
                       standing=(0, 0), groups=(4, 6), speed_m_s=(0.8, 1.4), rank_gap_m=2.5,
                       patterns=("rank", "rank", "rank", "pairs", "overtake", "scatter")),
}  # fmt: skip


def _overlap(r, s, margin: float) -> bool:
    return not (r[1] + margin <= s[0] or s[1] + margin <= r[0] or
                r[3] + margin <= s[2] or s[3] + margin <= r[2])  # fmt: skip


def _route(rng: np.random.Generator, cfg: GenConfig) -> list[Leg]:
    """Corridor legs from the origin; turns left or right without touching earlier legs."""
    turns = int(rng.integers(cfg.turns[0], cfg.turns[1] + 1))
    width = float(rng.uniform(*cfg.width_m))
    legs = [Leg(np.zeros(2), np.array([1.0, 0.0]), float(rng.uniform(*cfg.leg_length_m)), width)]
    for _ in range(turns):
        prev = legs[-1]
        for _try in range(8):
            side = 1.0 if rng.random() < 0.5 else -1.0
            w = float(np.clip(width * rng.uniform(0.7, 1.3), *cfg.width_m))
            leg = Leg(prev.end, side * prev.left, float(rng.uniform(*cfg.leg_length_m)), w)
            r = leg.rect(0.0, w / 2 + 1.0)
            if not any(_overlap(r, o.rect(2.5, o.width / 2), 1.0) for o in legs[:-1]):
                legs.append(leg)
                break
        else:
            break
    return legs


def _raster(rects: list[tuple], pad: float) -> tuple[np.ndarray, float, float]:
    x0 = min(r[0] for r in rects) - pad
    y0 = min(r[2] for r in rects) - pad
    x1 = max(r[1] for r in rects) + pad
    y1 = max(r[3] for r in rects) + pad
    nx, ny = int(np.ceil((x1 - x0) / CELL_M)), int(np.ceil((y1 - y0) / CELL_M))
    free = np.zeros((nx, ny), bool)
    for r in rects:
        i0, i1 = int(round((r[0] - x0) / CELL_M)), int(round((r[1] - x0) / CELL_M))
        j0, j1 = int(round((r[2] - y0) / CELL_M)), int(round((r[3] - y0) / CELL_M))
        free[i0:i1, j0:j1] = True
    return free, x0, y0


def wall_boxes(free_rects: list[tuple]) -> list[tuple]:
    """Boxes (x0, x1, y0, y1) covering the 0.2 m band around the union of ``free_rects``."""
    from scipy import ndimage

    k = int(round(WALL_M / CELL_M))
    free, x0, y0 = _raster(free_rects, WALL_M + CELL_M)
    band = ndimage.binary_dilation(free, np.ones((2 * k + 1, 2 * k + 1), bool)) & ~free
    boxes, open_runs = [], {}
    for i in range(band.shape[0] + 1):
        row = band[i] if i < band.shape[0] else np.zeros(band.shape[1], bool)
        edges = np.flatnonzero(np.diff(np.concatenate([[0], row.astype(int), [0]])))
        runs = set(zip(edges[::2], edges[1::2], strict=True))
        for run in list(open_runs):
            if run not in runs:  # the run ends: emit the box it grew
                start = open_runs.pop(run)
                boxes.append((x0 + start * CELL_M, x0 + i * CELL_M,
                              y0 + run[0] * CELL_M, y0 + run[1] * CELL_M))  # fmt: skip
        for run in runs:
            open_runs.setdefault(run, i)
    return [tuple(round(v, 3) for v in b) for b in boxes]


@dataclass
class Scene:
    """A generated scene: the scenario mapping (as a YAML file holds it) and its world's boxes."""

    name: str
    scenario: dict
    ground: tuple[float, float, float, float]
    boxes: list[tuple]

    def write(self, folder: str | Path, worlds: str | Path | None = None) -> Path:
        """``folder/NAME.yaml`` and its world ``worlds/NAME.sdf`` (default ``folder/worlds``,
        where the scenario finds it; the package's sdf/worlds/ is the other place it looks);
        returns the YAML's path."""
        folder = Path(folder)
        worlds = Path(worlds) if worlds is not None else folder / "worlds"
        worlds.mkdir(parents=True, exist_ok=True)
        folder.mkdir(parents=True, exist_ok=True)
        sdf = world_sdf(
            self.name.replace("-", "_"), self.ground, self.boxes, "crowdsteer.world.procgen"
        )
        (worlds / f"{self.name}.sdf").write_text(sdf)
        path = folder / f"{self.name}.yaml"
        path.write_text(yaml.safe_dump(self.scenario, sort_keys=False, width=100))
        return path


class _Builder(CrowdPatterns):
    """The route's rectangles, obstacles and crowd of one scene, drawn in a fixed order."""

    def __init__(self, rng: np.random.Generator, cfg: GenConfig, legs: list[Leg]):
        self.rng, self.cfg, self.legs = rng, cfg, legs
        self.free = [legs[0].rect(2.5, legs[0].width / 2)]  # room behind the start
        self.free += [leg.rect(leg.width / 2, leg.width / 2) for leg in legs[1:]]
        self.obstacles: list[tuple] = []
        self.groups: list[dict] = []
        self.rank_x: list[float] = []  # spawn rows of the ranks drawn so far (GenConfig.rank_gap_m)
        self.branches: list[tuple[int, float, float]] = []  # leg index, along, side

    def u(self, lo, hi) -> float:
        return float(self.rng.uniform(lo, hi))

    # -- geometry ------------------------------------------------------------------------------
    def rooms_and_branches(self) -> None:
        for k, leg in enumerate(self.legs):
            if leg.length > 6.0 and self.rng.random() < self.cfg.room_prob:
                mid, size = self.u(3.0, leg.length - 3.0), self.u(5.0, 8.0)
                room = Leg(leg.point(mid - size / 2, 0.0), leg.heading, size, max(size, leg.width))
                self.free.append(room.rect())
            if leg.length > 6.0 and self.rng.random() < self.cfg.branch_prob:
                along = self.u(2.5, leg.length - 2.0) if k else self.u(3.5, leg.length - 2.0)
                width = self.u(1.2, min(2.5, leg.width + 0.5))
                sides = (1.0, -1.0) if self.rng.random() < 0.5 else (self.rng.choice([1.0, -1.0]),)
                for side in sides:
                    stub = Leg(leg.point(along, 0.0), side * leg.left, leg.width / 2 + self.u(2, 4),
                               width)  # fmt: skip
                    self.free.append(stub.rect())
                    self.branches.append((k, along, float(side)))

    def pinches_and_boxes(self) -> None:
        for k, leg in enumerate(self.legs):
            if leg.length < 4.0 or self.rng.random() >= self.cfg.pinch_prob:
                continue
            along = self.u(2.0 if k else self.cfg.start_clear_m, leg.length - 1.5)
            gap = self.u(*self.cfg.pinch_gap_m)
            half = leg.width / 2
            if leg.width > 2 * gap + 0.3 and self.rng.random() < 0.4:  # a pillar: two gaps
                self._box(leg, along, -half + gap, half - gap, 0.3)
            elif leg.width > gap + 0.2:  # a partition with one gap at a wall or in between
                at = self.u(-half + gap / 2, half - gap / 2)
                if at - gap / 2 > -half + 0.05:
                    self._box(leg, along, -half, at - gap / 2, 0.3)
                if at + gap / 2 < half - 0.05:
                    self._box(leg, along, at + gap / 2, half, 0.3)
        if self.cfg.chicane_prob:  # no draw otherwise: older presets keep their scenes
            self.chicanes()
        for _ in range(int(self.rng.integers(self.cfg.boxes[0], self.cfg.boxes[1] + 1))):
            k = int(self.rng.integers(len(self.legs)))
            leg = self.legs[k]
            size = self.u(0.4, 0.8)
            if leg.width < size + 1.0 or leg.length < 4.0:
                continue  # a box must leave at least 1 m to pass
            across = self.u(-leg.width / 2 + size / 2, leg.width / 2 - size / 2 - 1.0)
            across *= self.rng.choice([1.0, -1.0])
            along = self.u(2.0 if k else self.cfg.start_clear_m, leg.length - 1.0)
            self._box(leg, along, across - size / 2, across + size / 2, size)

    def chicanes(self) -> None:
        """2-3 partitions 0.3-1.0 m deep, each leaving one gap at alternating walls, with
        1.2-2.5 m of free corridor between them."""
        for k, leg in enumerate(self.legs):
            if leg.width > 3.2 or leg.length < 6.0 or self.rng.random() >= self.cfg.chicane_prob:
                continue
            c = self.cfg.start_clear_m
            along = self.u(2.0, 3.0) if k else self.u(c, c + 1.0)
            side = float(self.rng.choice([1.0, -1.0]))  # +1: the gap at the leg's left wall
            half = leg.width / 2
            for _ in range(int(self.rng.integers(2, 4))):
                depth, gap = self.u(0.3, 1.0), self.u(*self.cfg.pinch_gap_m)
                if along + depth > leg.length - 1.5:
                    break
                lo, hi = (-half, half - gap) if side > 0 else (-half + gap, half)
                self._box(leg, along + depth / 2, lo, hi, depth)
                along += depth + self.u(1.2, 2.5)
                side = -side

    def _box(self, leg: Leg, along: float, lo: float, hi: float, depth: float) -> None:
        a, b = leg.point(along - depth / 2, lo), leg.point(along + depth / 2, hi)
        self.obstacles.append((min(a[0], b[0]), max(a[0], b[0]), min(a[1], b[1]), max(a[1], b[1])))


def _rects(b: np.ndarray) -> np.ndarray:
    """Boxes (x0, x1, y0, y1) as geometry.py rectangles (cx, cy, yaw, half_x, half_y)."""
    return np.column_stack([(b[:, 0] + b[:, 1]) / 2, (b[:, 2] + b[:, 3]) / 2, np.zeros(len(b)),
                            (b[:, 1] - b[:, 0]) / 2, (b[:, 3] - b[:, 2]) / 2])  # fmt: skip


def passage_m(boxes: list[tuple], goal: np.ndarray) -> float:
    """Least passage space (m) between the start (origin) and ``goal`` among ``boxes``."""
    from crowdsteer.world.lps import least_passage_space

    b = np.array(boxes, float)
    rects = _rects(b)
    bounds = (b[:, 0].min(), b[:, 1].max(), b[:, 2].min(), b[:, 3].max())
    return least_passage_space(rects, np.zeros((0, 3)), np.zeros(2), goal, bounds, 0.05)


def generate(seed: int, cfg: GenConfig = GenConfig(), name: str | None = None) -> Scene:
    """The scene of ``seed``: route, walls, obstacles and crowd (same seed, same scene)."""
    rng = np.random.default_rng([seed, 0x5CE9E])
    legs = _route(rng, cfg)
    b = _Builder(rng, cfg, legs)
    b.rooms_and_branches()
    b.pinches_and_boxes()
    b.crowd()
    walls = wall_boxes(b.free)
    goal = legs[-1].point(legs[-1].length - 0.5, 0.0)
    obstacles = [tuple(round(v, 3) for v in o) for o in b.obstacles]
    # A partition and a box can together close the way: drop obstacles, last first, until a
    # Turtlebot fits through everywhere (GenConfig.min_passage_m; the grid returns 0.6 m as
    # 0.5999999983, hence the 1e-6).
    while obstacles and passage_m(walls + obstacles, goal) < cfg.min_passage_m - 1e-6:
        obstacles.pop()
    boxes = walls + obstacles
    xs = [v for r in boxes for v in r[:2]]
    ys = [v for r in boxes for v in r[2:]]
    ground = (min(xs) - 0.5, max(xs) + 0.5, min(ys) - 0.5, max(ys) + 0.5)
    corners = [r3(leg.end) for leg in legs[:-1]]
    length = sum(leg.length for leg in legs)
    name = name or f"gen-{seed}"
    robot = {"profile": "turtlebot2",
             "start": {"x": 0.0, "y": r3([-0.15, 0.15]), "yaw": [-0.2, 0.2]},
             "goal": {"x": r3(goal[0]), "y": r3(goal[1])}}  # fmt: skip
    if corners:
        robot["waypoints"] = corners
    scenario = {
        "name": name,
        "description": "Generated scene (crowdsteer.world.procgen).",
        "world": f"worlds/{name}.sdf",
        "time_limit_s": r3(30.0 + 2.5 * length),
        "robots": [robot],
    }
    inside = [g for g in b.groups if _inside(g, b.free)]
    if inside:
        scenario["pedestrians"] = inside
    scene = _drop_unplaceable(Scene(name, scenario, ground, boxes))
    people = sum(g["count"] for g in scene.scenario.get("pedestrians", []))
    scene.scenario["description"] = (
        f"Generated scene (crowdsteer.world.procgen, seed {seed}): {len(legs) - 1} turns, "
        f"{len(b.branches)} branches, {len(obstacles)} obstacles, {people} people."
    )
    return scene


def _inside(group: dict, free: list[tuple]) -> bool:
    """Whether a group's spawn box (corners) and route lie in the walled space: outside the
    walls the sampler's clearance test would pass too."""
    sx, sy = group["spawn"]["x"], group["spawn"]["y"]
    sx, sy = (sx, sx) if np.isscalar(sx) else sx, (sy, sy) if np.isscalar(sy) else sy
    pts = [(x, y) for x in sx for y in sy] + [tuple(p) for p in group.get("route", [])]
    return all(any(r[0] <= x <= r[1] and r[2] <= y <= r[3] for r in free) for x, y in pts)


def _drop_unplaceable(scene: Scene, seeds: range = range(8)) -> Scene:
    """The scene without the walker groups the real sampler cannot place (a spawn box that
    walls, obstacles or the group's own spacing leave no room in) for some of ``seeds``."""
    import re
    import tempfile

    from crowdsteer.world.geometry import min_distance
    from crowdsteer.world.sampling import sample_episode
    from crowdsteer.world.scenario import ScenarioError, load_scenario

    walls = (_rects(np.array(scene.boxes, float)), np.zeros((0, 3)))
    with tempfile.TemporaryDirectory() as tmp:
        while True:
            scenario = load_scenario(scene.write(tmp))
            try:
                bad = None
                for s in seeds:
                    starts = sample_episode(scenario, s, walls).pedestrians.start
                    # Ranks and pair partners are placed by construction, without the
                    # sampler's wall test: check them here.
                    if len(starts) and (min_distance(starts, *walls) <= 0.3).any():
                        first_bad = int(np.argmax(min_distance(starts, *walls) <= 0.3))
                        ends = np.cumsum([g.count for g in scenario.pedestrians])
                        bad = int(np.searchsorted(ends, first_bad, side="right"))
                        break
                if bad is None:
                    return scene
            except ScenarioError as exc:
                m = re.match(r"pedestrians\[(\d+)\]", exc.field_path)
                if m is None:
                    raise
                bad = int(m.group(1))
            del scene.scenario["pedestrians"][bad]
            if not scene.scenario["pedestrians"]:
                del scene.scenario["pedestrians"]


def main(argv: list[str] | None = None) -> int:
    import argparse

    p = argparse.ArgumentParser(description="Write generated scenes (YAML + SDF) to a folder.")
    p.add_argument("--preset", default="train", choices=sorted(PRESETS))
    p.add_argument("--seed", type=int, default=0, help="first scene seed")
    p.add_argument("--count", type=int, default=1)
    p.add_argument("--prefix", default=None, help="scene names PREFIX-k (default gen-PRESET)")
    p.add_argument("--out", required=True, help="folder for the scenario files")
    p.add_argument("--worlds", default=None, help="folder for the SDF files (default OUT/worlds)")
    a = p.parse_args(argv)
    prefix = a.prefix or f"gen-{a.preset}"
    for k, s in enumerate(range(a.seed, a.seed + a.count)):
        scene = generate(s, PRESETS[a.preset], name=f"{prefix}-{k}")
        print(scene.write(a.out, a.worlds))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
