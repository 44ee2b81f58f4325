"""Least passage space (LPS): the narrowest gap the robot must pass on its best way to the goal.

LPS = 2 x the largest clearance c such that start and goal are connected through free space
whose distance to every obstacle exceeds c (a maximin path on a grid). Shapes follow
geometry.py conventions; the grid spacing bounds the error (+- one cell).
"""

from __future__ import annotations

import numpy as np
from scipy import ndimage

from crowdsteer.world.geometry import min_distance


def clearance_grid(
    rects: np.ndarray,
    circles: np.ndarray,
    bounds: tuple[float, float, float, float],
    resolution: float = 0.05,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Distance to the nearest obstacle (m) at cell centres; returns (grid, xs, ys)."""
    x0, x1, y0, y1 = bounds
    xs = np.arange(x0, x1 + 1e-9, resolution)
    ys = np.arange(y0, y1 + 1e-9, resolution)
    gx, gy = np.meshgrid(xs, ys, indexing="ij")
    pts = np.column_stack([gx.ravel(), gy.ravel()])
    out = np.empty(pts.shape[0])
    for k in range(0, pts.shape[0], 20000):
        out[k : k + 20000] = min_distance(pts[k : k + 20000], rects, circles)
    return out.reshape(gx.shape), xs, ys


def least_passage_space(
    rects: np.ndarray,
    circles: np.ndarray,
    start: np.ndarray,
    goal: np.ndarray,
    bounds: tuple[float, float, float, float],
    resolution: float = 0.05,
) -> float:
    """LPS (m) between ``start`` and ``goal``; inf if they are connected with unbounded room."""
    grid, xs, ys = clearance_grid(rects, circles, bounds, resolution)
    si = (np.abs(xs - start[0]).argmin(), np.abs(ys - start[1]).argmin())
    gi = (np.abs(xs - goal[0]).argmin(), np.abs(ys - goal[1]).argmin())
    hi = min(grid[si], grid[gi])
    lo = 0.0

    def connected(c: float) -> bool:
        labels, _ = ndimage.label(grid > c)
        return labels[si] != 0 and labels[si] == labels[gi]

    if not connected(lo):
        return 0.0
    for _ in range(30):
        mid = 0.5 * (lo + hi)
        if connected(mid):
            lo = mid
        else:
            hi = mid
    return 2.0 * lo
