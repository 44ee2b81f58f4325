"""The crowd of a generated scene: its walker groups drawn from patterns (oncoming ranks,
single files keeping to one side, pairs, cross flows out of the branches, overtaking walkers,
scattered walkers) and its standing people, in the scene's world frame W (metres).

``CrowdPatterns`` is a part of ``procgen._Builder``: it reads the builder's ``rng``, ``cfg``
(a ``GenConfig``), ``legs`` and ``branches``, appends scenario ``pedestrians`` entries to
``groups`` and the spawn rows of its ranks (m along the first leg) to ``rank_x``; the route's
geometry is drawn in procgen.py first.
"""

from __future__ import annotations

import numpy as np

from crowdsteer.world.procgen_route import Leg, r3


class CrowdPatterns:
    """Walker groups and standing people of a generated scene (see the module docstring)."""

    def _path(self) -> list[np.ndarray]:
        return [self.legs[0].start] + [leg.end for leg in self.legs]

    def _lane(self, pts: list[np.ndarray], offset: float) -> list[list[float]]:
        """Points of the polyline ``pts`` shifted ``offset`` m to its walkers' right."""
        out = []
        for i, p in enumerate(pts):
            d_in = pts[i] - pts[i - 1] if i else pts[1] - pts[0]
            d_out = pts[i + 1] - pts[i] if i + 1 < len(pts) else d_in
            shift = np.zeros(2)
            for d in {tuple(np.sign(d_in)), tuple(np.sign(d_out))}:
                shift += offset * np.array([d[1], -d[0]])  # right of the walking direction
            out.append(r3(p + shift))
        return out

    def _spawn_box(self, leg: Leg, along: tuple[float, float], across: tuple[float, float]):
        a, b = leg.point(along[0], across[0]), leg.point(along[1], across[1])
        return {"x": r3(sorted([a[0], b[0]])), "y": r3(sorted([a[1], b[1]]))}

    def _group(self, count: int, spawn: dict, route, speed: float, **extra) -> None:
        g = {"count": int(count), "spawn": spawn, "route": route, "speed_mean": r3(speed),
             "speed_std": 0.1, "robot_aware": bool(self.rng.random() < self.cfg.robot_aware_share),
             **extra}  # fmt: skip
        self.groups.append(g)

    def crowd(self) -> None:
        n = int(self.rng.integers(self.cfg.groups[0], self.cfg.groups[1] + 1))
        path = self._path()
        for _ in range(n):
            pattern = str(self.rng.choice(self.cfg.patterns))
            getattr(self, f"_{pattern}")(path)
        for _ in range(int(self.rng.integers(self.cfg.standing[0], self.cfg.standing[1] + 1))):
            k = int(self.rng.integers(len(self.legs)))
            leg = self.legs[k]
            if leg.width < 2.0:
                continue  # a standing person must leave room to pass
            side = self.rng.choice([1.0, -1.0]) * (leg.width / 2 - 0.45)
            along = self.u(1.5, leg.length) if k else self.u(3.0, leg.length)
            p = leg.point(along, side)
            self.groups.append({"count": 1, "behaviour": "stand",
                                "spawn": {"x": r3(p[0]), "y": r3(p[1])}})  # fmt: skip

    def _ahead(self, span: float = 3.0) -> tuple[int, Leg, float, float]:
        """A leg and a stretch ``[lo, hi]`` (m along it) at least 3 m of route ahead of the
        start, ``span`` long where the leg allows."""
        k = int(self.rng.integers(len(self.legs)))
        leg = self.legs[k]
        first = 3.0 if k == 0 else 0.5
        hi = self.u(min(first + span, leg.length), leg.length)
        return k, leg, max(first, hi - span), hi

    def _toward_robot(self, k: int, leg: Leg, along: float) -> list[np.ndarray]:
        return (
            [leg.point(along, 0.0)]
            + [self.legs[j].start for j in range(k, -1, -1)]
            + [self.legs[0].point(-1.5, 0.0)]
        )

    def _speed(self) -> float:
        return self.u(*self.cfg.speed_m_s)

    def _rank(self, path) -> None:
        leg = self.legs[0]
        if leg.length < 5.0 or leg.width < 2.0:
            return self._file(path)
        count = int(np.clip(round(leg.width / 0.9), 2, 6))
        x = self.u(4.0, leg.length)
        gap = self.cfg.rank_gap_m
        if gap > 0.0:  # redraw (a few times) a rank that would walk inside another
            for _ in range(8):
                if all(abs(x - t) >= gap for t in self.rank_x):
                    break
                x = self.u(4.0, leg.length)
            else:
                return self._pairs(path)
            self.rank_x.append(x)
        half = leg.width / 2 - 0.45
        self._group(count, {"x": r3([x, x + 1.0]), "y": r3([-half, half])}, [[-1.5, 0.0]],
                    self._speed(), layout="row", pairs=int(self.rng.integers(0, count // 2 + 1)),
                    route_jitter_m=0.2)  # fmt: skip

    def _file(self, path) -> None:
        count = int(self.rng.integers(2, 5))
        k, leg, lo, along = self._ahead(1.6 * count + 0.5)
        count = int(np.clip((along - lo) // 1.6, 1, count))  # 1.5 m apart in the file
        offset = min(0.5, leg.width / 2 - 0.4) if leg.width > 1.6 else 0.0
        lane = self._lane(self._toward_robot(k, leg, along), offset)
        # Walking toward the robot, their right is the leg's left.
        spawn = self._spawn_box(leg, (lo, along), (offset - 0.05, offset + 0.05))
        self._group(count, spawn, lane[1:], self._speed(), speed_std=0.05, spawn_spacing_m=1.5,
                    route_jitter_m=0.05)  # fmt: skip

    def _pairs(self, path) -> None:
        k, leg, lo, along = self._ahead()
        if leg.width < 1.8:
            return self._file(path)
        pts = self._toward_robot(k, leg, along)
        half = leg.width / 2 - 0.5
        spawn = self._spawn_box(leg, (lo, along), (-half, half))
        count = 2 * int(self.rng.integers(1, 3))
        self._group(count, spawn, self._lane(pts, 0.0)[1:], self._speed(), pairs=count // 2,
                    route_jitter_m=0.3)  # fmt: skip

    def _cross(self, path) -> None:
        if not self.branches:
            return self._scatter(path)
        k, along, side = self.branches[int(self.rng.integers(len(self.branches)))]
        leg = self.legs[k]
        a = leg.point(along, side * (leg.width / 2 + 1.5))
        b = leg.point(along, -side * (leg.width / 2 + 1.5))
        if (k, along, -side) not in self.branches:
            b = leg.point(along - self.u(2.0, 4.0), 0.0)  # a T: turn into the main corridor
        eta = (sum(lg.length for lg in self.legs[:k]) + along) / 0.6  # when the robot is there
        spawn = {
            "x": r3(sorted([a[0] - 0.3, a[0] + 0.3])),
            "y": r3(sorted([a[1] - 0.3, a[1] + 0.3])),
        }
        self._group(int(self.rng.integers(1, 4)), spawn, [r3(b)], self._speed(),
                    start_time_s=r3([max(0.0, eta - 12.0), eta]), route_jitter_m=0.2)  # fmt: skip

    def _overtake(self, path) -> None:
        leg = self.legs[0]
        spawn = self._spawn_box(leg, (-2.2, -1.0), (-leg.width / 2 + 0.4, leg.width / 2 - 0.4))
        self._group(int(self.rng.integers(1, 3)), spawn, self._lane(path, 0.0)[1:],
                    self.u(max(1.1, self.cfg.speed_m_s[0]), max(1.2, self.cfg.speed_m_s[1])),
                    route_jitter_m=0.2, start_time_s=r3([0.0, 4.0]))  # fmt: skip

    def _scatter(self, path) -> None:
        k, leg, lo, along = self._ahead()
        half = max(0.1, leg.width / 2 - 0.5)
        spawn = self._spawn_box(leg, (lo, along), (-half, half))
        toward = self.rng.random() < 0.7
        pts = self._toward_robot(k, leg, along) if toward else [leg.point(along, 0.0)] + [
            lg.end for lg in self.legs[k:]]  # fmt: skip
        self._group(int(self.rng.integers(1, 5)), spawn, self._lane(pts, 0.0)[1:], self._speed(),
                    route_jitter_m=min(0.5, half))  # fmt: skip
