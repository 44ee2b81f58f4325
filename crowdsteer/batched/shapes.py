"""Shape tables of the batched world: convex prisms and circles in arrays, and the walker's body.

The depth kernel sees every shape as a convex polygon (edges as outward normals and offsets) or a
circle, each with a height span; the lidar kernel sees rectangles and circles cut at its height
(``crowdsteer.world.geometry`` conventions). Everything here is pure numpy.

The walker the depth camera sees is the Diagram's own mesh, ``sdf/pedestrian/pedestrian.obj``,
read here: each connected part becomes the prism of its convex footprint over its height span.
The legs and torso are prisms in the mesh too, so they match exactly; the faceted head is the one
part that is not, and becomes the prism that holds it (the depth parity test measures what that
costs: a few pixels at the head's top and bottom rims, only beyond ~2.5 m where heads enter the
image).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

MAX_EDGES = 8  # polygons with fewer edges are padded with edges that never cut
FAR_XY = 1.0e6  # where padding shapes sit: beyond every range, with zero size


def convex_hull(points: np.ndarray) -> np.ndarray:
    """Counter-clockwise convex hull (H, 2) of points (P, 2) (monotone chain)."""
    pts = np.unique(np.round(np.asarray(points, float), 9), axis=0)
    if len(pts) < 3:
        return pts

    def cross(o, a, b) -> float:
        return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])

    def half(seq):
        out: list = []
        for p in seq:
            while len(out) >= 2 and cross(out[-2], out[-1], p) <= 0:
                out.pop()
            out.append(p)
        return out

    lower, upper = half(pts), half(pts[::-1])
    return np.array(lower[:-1] + upper[:-1])


def polygon_edges(verts: np.ndarray) -> np.ndarray:
    """Edges (..., MAX_EDGES, 3) = (n_x, n_y, c) of CCW convex polygons (..., V, 2): a point p is
    inside where n . p <= c for every edge. Missing edges are (0, 0, 1): never cut."""
    v = np.asarray(verts, float)
    nxt = np.roll(v, -1, axis=-2)
    e = nxt - v
    n = np.stack([e[..., 1], -e[..., 0]], axis=-1)  # outward for a CCW polygon
    norm = np.linalg.norm(n, axis=-1, keepdims=True)
    n = np.divide(n, norm, out=np.zeros_like(n), where=norm > 1e-12)
    c = np.sum(n * v, axis=-1)
    c = np.where(norm[..., 0] > 1e-12, c, 1.0)
    out = np.zeros((*v.shape[:-2], MAX_EDGES, 3))
    out[..., 2] = 1.0
    k = v.shape[-2]
    out[..., :k, 0:2] = n
    out[..., :k, 2] = c
    return out


def pad_vertices(verts: np.ndarray, count: int = MAX_EDGES) -> np.ndarray:
    """A polygon (V, 2), V <= count, with its last vertex repeated up to ``count`` vertices."""
    if len(verts) > count:
        raise ValueError(f"a polygon of {len(verts)} vertices; at most {count} are supported")
    return np.vstack([verts, np.repeat(verts[-1:], count - len(verts), axis=0)])


def rect_vertices(rects: np.ndarray) -> np.ndarray:
    """Corners (..., 4, 2), counter-clockwise, of rectangles (..., 5) = (cx, cy, yaw, hx, hy)."""
    r = np.asarray(rects, float)
    sx = np.array([-1.0, 1.0, 1.0, -1.0])
    sy = np.array([-1.0, -1.0, 1.0, 1.0])
    c, s = np.cos(r[..., 2:3]), np.sin(r[..., 2:3])
    lx, ly = sx * r[..., 3:4], sy * r[..., 4:5]
    return np.stack([r[..., 0:1] + c * lx - s * ly, r[..., 1:2] + s * lx + c * ly], axis=-1)


def place(verts: np.ndarray, pose: np.ndarray) -> np.ndarray:
    """Body-frame vertices (..., V, 2) placed at poses (..., 3) = (x, y, yaw) in W."""
    c, s = np.cos(pose[..., 2])[..., None], np.sin(pose[..., 2])[..., None]
    x, y = verts[..., 0], verts[..., 1]
    return np.stack([pose[..., 0:1] + c * x - s * y, pose[..., 1:2] + s * x + c * y], axis=-1)


def bounding_discs(verts: np.ndarray) -> np.ndarray:
    """(..., 3) centre and radius of a disc holding each polygon (..., V, 2)."""
    centre = 0.5 * (verts.max(axis=-2) + verts.min(axis=-2))
    r = np.linalg.norm(verts - centre[..., None, :], axis=-1).max(axis=-1)
    return np.concatenate([centre, r[..., None]], axis=-1)


def read_obj_parts(path: Path) -> list[tuple[np.ndarray, float, float, bool]]:
    """The connected parts of an OBJ mesh as prisms: (CCW footprint hull (V, 2), z_lo, z_hi,
    exact), ``exact`` when every vertex of the part lies on its bottom or top plane."""
    verts, faces = [], []
    for line in Path(path).read_text().splitlines():
        if line.startswith("v "):
            verts.append([float(x) for x in line.split()[1:4]])
        elif line.startswith("f "):
            faces.append([int(tok.split("/")[0]) - 1 for tok in line.split()[1:]])
    v = np.array(verts)
    parent = list(range(len(v)))

    def root(i: int) -> int:
        while parent[i] != i:
            parent[i] = parent[parent[i]]
            i = parent[i]
        return i

    for f in faces:
        for a in f[1:]:
            parent[root(a)] = root(f[0])
    parts = {}
    for i in range(len(v)):
        parts.setdefault(root(i), []).append(i)
    out = []
    for idx in parts.values():
        p = v[idx]
        lo, hi = float(p[:, 2].min()), float(p[:, 2].max())
        exact = bool(
            np.all(np.isclose(p[:, 2], lo, atol=1e-6) | np.isclose(p[:, 2], hi, atol=1e-6))
        )
        out.append((convex_hull(p[:, :2]), lo, hi, exact))
    return sorted(out, key=lambda part: part[1])
