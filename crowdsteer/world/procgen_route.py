"""The route of a generated scene: its corridor legs (centre line, heading, length, width) in
the world frame W (metres), on which procgen.py cuts the walls and procgen_crowds.py places the
walkers, and the rounding of the numbers written to scenario files."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


def r3(x) -> float | list[float]:
    """``x`` (a number or a sequence) rounded to mm, as plain floats for the scenario YAML."""
    return round(float(x), 3) if np.isscalar(x) else [round(float(v), 3) for v in x]


@dataclass
class Leg:
    """One straight corridor leg of the route (axis-aligned)."""

    start: np.ndarray  # (2,) centre-line point where the leg begins
    heading: np.ndarray  # (2,) unit, axis-aligned
    length: float
    width: float

    @property
    def end(self) -> np.ndarray:
        return self.start + self.heading * self.length

    @property
    def left(self) -> np.ndarray:
        return np.array([-self.heading[1], self.heading[0]])

    def rect(self, back: float = 0.0, ahead: float = 0.0) -> tuple[float, float, float, float]:
        """Bounds (x0, x1, y0, y1) of the leg, extended ``back`` and ``ahead`` along it."""
        a = self.start - self.heading * back + self.left * self.width / 2
        b = self.end + self.heading * ahead - self.left * self.width / 2
        return (min(a[0], b[0]), max(a[0], b[0]), min(a[1], b[1]), max(a[1], b[1]))

    def point(self, along: float, across: float) -> np.ndarray:
        return self.start + self.heading * along + self.left * across
