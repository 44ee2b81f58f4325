"""Compiled sensor kernels of the batched world: the 2-D lidar and the column-cast depth image.

Every shape of the extruded world stands upright on the floor, so a lidar beam is a 2-D ray and
every pixel of a level depth camera's column ``u`` lies on one vertical plane: the pixel's ray is
the column's horizontal ray rising or falling at a slope set by its row. Each kernel loops over
robots (``prange``: one thread per core), culls shapes by range and by the angle they subtend, and
intersects the rest exactly:

- lidar: the slab test against rectangles (cx, cy, yaw, hx, hy) and the quadratic against circles
  (cx, cy, r), as ``crowdsteer.world.geometry`` does for the Diagram's ``Lidar2D``;
- depth: convex polygons given by their edges' outward normals and offsets (n_x, n_y, c: inside
  where n . p <= c) and circles, each with a height span [z_lo, z_hi]; a pixel sees the nearest
  shape whose span holds its ray's height there (side faces, and tops and bottoms crossed inside
  the footprint), at its depth along the optical axis, as the VTK render does.

Conventions: metres and radians in the world frame W; depth images (rows, cols) with row 0 at the
top, as Drake's ``RgbdSensor`` writes them. No pydrake, no torch.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit, prange

_EPS = 1e-12


@njit(cache=True, inline="always")
def _wrap(a: float) -> float:
    return (a + math.pi) % (2.0 * math.pi) - math.pi


@njit(cache=True, inline="always")
def _slab(o: float, d: float, half: float) -> tuple[float, float]:
    if abs(d) < _EPS:
        if abs(o) <= half:
            return -np.inf, np.inf
        return np.inf, -np.inf
    t1 = (-half - o) / d
    t2 = (half - o) / d
    return (t1, t2) if t1 < t2 else (t2, t1)


@njit(cache=True, inline="always")
def _ray_rect(ox, oy, dx, dy, cx, cy, c, s, hx, hy) -> float:
    """Distance along the unit ray to the rectangle; inf on a miss, 0 from inside."""
    rx, ry = ox - cx, oy - cy
    lox, loy = c * rx + s * ry, -s * rx + c * ry
    ldx, ldy = c * dx + s * dy, -s * dx + c * dy
    a0, a1 = _slab(lox, ldx, hx)
    b0, b1 = _slab(loy, ldy, hy)
    t0, t1 = max(a0, b0), min(a1, b1)
    if t0 <= t1 and t1 >= 0.0:
        return max(t0, 0.0)
    return np.inf


@njit(cache=True, inline="always")
def _ray_circle(ox, oy, dx, dy, cx, cy, r) -> float:
    """Distance along the unit ray to the circle; inf on a miss, 0 from inside."""
    rx, ry = ox - cx, oy - cy
    b = rx * dx + ry * dy
    cc = rx * rx + ry * ry - r * r
    if cc <= 0.0:
        return 0.0
    disc = b * b - cc
    if disc < 0.0:
        return np.inf
    sq = math.sqrt(disc)
    if -b + sq < 0.0 or -b - sq < 0.0:
        return np.inf
    return -b - sq


@njit(cache=True, inline="always")
def _beam_span(a_lo, a_hi, a0, step, n) -> tuple[int, int]:
    """Indices [i0, i1] of beams at angles a0 + i * step (i < n) inside [a_lo, a_hi] (rad)."""
    i0 = int(math.ceil((a_lo - a0) / step - 1e-9))
    i1 = int(math.floor((a_hi - a0) / step + 1e-9))
    return max(i0, 0), min(i1, n - 1)


@njit(cache=True)
def _rect_angles(ox, oy, yaw, cx, cy, ang, hx, hy) -> tuple[float, float, bool]:
    """Angular span (lo, hi) about the heading ``yaw`` that a rectangle covers, and whether the
    origin is inside it."""
    c, s = math.cos(ang), math.sin(ang)
    rx, ry = ox - cx, oy - cy
    if abs(c * rx + s * ry) <= hx and abs(-s * rx + c * ry) <= hy:
        return -np.inf, np.inf, True
    mid = _wrap(math.atan2(cy - oy, cx - ox) - yaw)
    lo, hi = np.inf, -np.inf
    for sx in (-1.0, 1.0):
        for sy in (-1.0, 1.0):
            px = cx + c * sx * hx - s * sy * hy
            py = cy + s * sx * hx + c * sy * hy
            d = _wrap(math.atan2(py - oy, px - ox) - yaw - mid)
            lo, hi = min(lo, d), max(hi, d)
    return mid + lo, mid + hi, False


@njit(cache=True, parallel=True)
def lidar_scans(
    origins: np.ndarray,  # (M, 3) x, y, yaw of each sensor
    slot: np.ndarray,  # (M,) the world (batch row) of each sensor
    scene: np.ndarray,  # (M,) index into the static arrays
    owner: np.ndarray,  # (M,) robot index of each sensor within its world
    static_rects: np.ndarray,  # (K, S, 5)
    static_circles: np.ndarray,  # (K, C, 3)
    dyn_rects: np.ndarray,  # (B, S', 5)
    dyn_rect_owner: np.ndarray,  # (B, S') robot index, -1 for walkers
    dyn_circles: np.ndarray,  # (B, C', 3)
    dyn_circle_owner: np.ndarray,  # (B, C')
    fov: float,
    n_beams: int,
    max_range: float,
) -> np.ndarray:
    """Ranges (M, n_beams) in metres, beam 0 rightmost, capped at ``max_range``."""
    m_count = origins.shape[0]
    out = np.full((m_count, n_beams), max_range)
    a0 = -fov / 2.0
    step = fov / (n_beams - 1) if n_beams > 1 else 0.0
    for m in prange(m_count):
        ox, oy, yaw = origins[m, 0], origins[m, 1], origins[m, 2]
        b, k, me = slot[m], scene[m], owner[m]
        row = out[m]
        for src in range(2):
            rects = static_rects[k] if src == 0 else dyn_rects[b]
            for j in range(rects.shape[0]):
                if src == 1 and dyn_rect_owner[b, j] == me:
                    continue
                cx, cy, ang, hx, hy = (
                    rects[j, 0],
                    rects[j, 1],
                    rects[j, 2],
                    rects[j, 3],
                    rects[j, 4],
                )
                if math.hypot(cx - ox, cy - oy) - math.hypot(hx, hy) > max_range:
                    continue
                lo, hi, inside = _rect_angles(ox, oy, yaw, cx, cy, ang, hx, hy)
                if inside:
                    row[:] = 0.0
                    continue
                c, s = math.cos(ang), math.sin(ang)
                for shift in (-2.0 * math.pi, 0.0, 2.0 * math.pi):
                    i0, i1 = _beam_span(lo + shift, hi + shift, a0, step, n_beams)
                    for i in range(i0, i1 + 1):
                        a = yaw + a0 + i * step
                        t = _ray_rect(ox, oy, math.cos(a), math.sin(a), cx, cy, c, s, hx, hy)
                        if t < row[i]:
                            row[i] = t
            circles = static_circles[k] if src == 0 else dyn_circles[b]
            for j in range(circles.shape[0]):
                if src == 1 and dyn_circle_owner[b, j] == me:
                    continue
                cx, cy, r = circles[j, 0], circles[j, 1], circles[j, 2]
                d = math.hypot(cx - ox, cy - oy)
                if d - r > max_range or r <= 0.0:
                    continue
                if d <= r:
                    row[:] = 0.0
                    continue
                mid = _wrap(math.atan2(cy - oy, cx - ox) - yaw)
                half = math.asin(min(r / d, 1.0))
                for shift in (-2.0 * math.pi, 0.0, 2.0 * math.pi):
                    i0, i1 = _beam_span(mid - half + shift, mid + half + shift, a0, step, n_beams)
                    for i in range(i0, i1 + 1):
                        a = yaw + a0 + i * step
                        t = _ray_circle(ox, oy, math.cos(a), math.sin(a), cx, cy, r)
                        if t < row[i]:
                            row[i] = t
        for i in range(n_beams):
            row[i] = min(row[i], max_range)
    return out


@njit(cache=True, inline="always")
def _poly_interval(ox, oy, dx, dy, edges) -> tuple[float, float]:
    """Parameters [z_in, z_out] of the ray o + z d inside a convex polygon given by its edges
    (E, 3) = (n_x, n_y, c); empty (z_in > z_out) on a miss."""
    z_in, z_out = -np.inf, np.inf
    for e in range(edges.shape[0]):
        nx, ny, c = edges[e, 0], edges[e, 1], edges[e, 2]
        den = nx * dx + ny * dy
        num = c - (nx * ox + ny * oy)
        if abs(den) < _EPS:
            if num < 0.0:
                return np.inf, -np.inf
        elif den > 0.0:
            z_out = min(z_out, num / den)
        else:
            z_in = max(z_in, num / den)
    return z_in, z_out


@njit(cache=True, inline="always")
def _circle_interval(ox, oy, dx, dy, cx, cy, r) -> tuple[float, float]:
    rx, ry = ox - cx, oy - cy
    a = dx * dx + dy * dy
    b = rx * dx + ry * dy
    cc = rx * rx + ry * ry - r * r
    disc = b * b - a * cc
    if disc < 0.0:
        return np.inf, -np.inf
    sq = math.sqrt(disc)
    return (-b - sq) / a, (-b + sq) / a


@njit(cache=True)
def _column_range(ox, oy, yaw, bx, by, br, cx_px, f, width, half_fov) -> tuple[int, int]:
    """Columns [u0, u1] a shape within the disc (bx, by, br) can appear in; all when the camera
    is inside the disc."""
    d = math.hypot(bx - ox, by - oy)
    if d <= br:
        return 0, width - 1
    mid = _wrap(math.atan2(by - oy, bx - ox) - yaw)
    half = math.asin(min(br / d, 1.0))
    lo, hi = mid - half, mid + half
    if hi < -half_fov or lo > half_fov:
        return 1, 0
    lo, hi = max(lo, -half_fov), min(hi, half_fov)
    # Column u looks at angle atan((cx - u) / f) to the left of the optical axis.
    u0 = int(math.floor(cx_px - f * math.tan(hi))) - 1
    u1 = int(math.ceil(cx_px - f * math.tan(lo))) + 1
    return max(u0, 0), min(u1, width - 1)


_MAX_CAND = 96


@njit(cache=True, inline="always")
def _place_polygon(edges, bound, x, y, yaw, out_edges, out_bound) -> None:
    """Body-frame polygon edges (E, 3) and bounding disc (3,) placed at (x, y, yaw) in W."""
    c, s = math.cos(yaw), math.sin(yaw)
    for e in range(edges.shape[0]):
        nx, ny = c * edges[e, 0] - s * edges[e, 1], s * edges[e, 0] + c * edges[e, 1]
        out_edges[e, 0], out_edges[e, 1] = nx, ny
        out_edges[e, 2] = edges[e, 2] + nx * x + ny * y
    out_bound[0] = x + c * bound[0] - s * bound[1]
    out_bound[1] = y + s * bound[0] + c * bound[1]
    out_bound[2] = bound[2]


@njit(cache=True, parallel=True)
def depth_images(
    cams: np.ndarray,  # (M, 4) x, y, yaw, height of each camera
    slot: np.ndarray,  # (M,) the world (batch row) of each camera
    scene: np.ndarray,  # (M,) index into the static arrays
    owner: np.ndarray,  # (M,) robot index of each camera within its world
    static_edges: np.ndarray,  # (K, P, E, 3) convex prisms in W
    static_bound: np.ndarray,  # (K, P, 3) bounding disc cx, cy, r (r = 0: padding)
    static_z: np.ndarray,  # (K, P, 2)
    static_circles: np.ndarray,  # (K, Q, 5) cx, cy, r, z_lo, z_hi
    walker_pose: np.ndarray,  # (B, N, 3) x, y, heading
    walker_present: np.ndarray,  # (B, N) bool
    walker_edges: np.ndarray,  # (Pw, E, 3) walker frame
    walker_bound: np.ndarray,  # (Pw, 3)
    walker_z: np.ndarray,  # (Pw, 2)
    robot_pose: np.ndarray,  # (B, R, 3) x, y, yaw
    robot_edges: np.ndarray,  # (R, Pr, E, 3) body frame
    robot_bound: np.ndarray,  # (R, Pr, 3)
    robot_z: np.ndarray,  # (R, Pr, 2)
    robot_circles: np.ndarray,  # (R, Qr, 5) body frame
    width: int,
    height: int,
    f: float,
    cx_px: float,
    cy_px: float,
    near: float,
    far: float,
) -> np.ndarray:
    """Depth (M, height, width) float32 along each camera's optical axis (m); inf where a pixel
    sees nothing nearer than ``far``. Geometry nearer than ``near`` is clipped away. A camera
    does not see its own robot's shapes (the Diagram's cannot: they are behind or below it)."""
    m_count = cams.shape[0]
    out = np.full((m_count, height, width), np.inf, dtype=np.float32)
    half_fov = math.atan((cx_px + 1.0) / f) + 1e-3
    inv_slope = np.empty(height)
    for v in range(height):
        sl = -(v - cy_px) / f  # height gained per metre of depth
        inv_slope[v] = 1.0 / sl if abs(sl) > _EPS else 0.0
    n_e = static_edges.shape[2]
    n_w, n_pw = walker_pose.shape[1], walker_edges.shape[0]
    n_r, n_pr, n_qr = robot_edges.shape[0], robot_edges.shape[1], robot_circles.shape[1]
    n_sp, n_sc = static_edges.shape[1], static_circles.shape[1]
    n_dp = n_w * n_pw + n_r * n_pr
    total = n_sp + n_dp + n_sc + n_r * n_qr
    reach = far * math.hypot(1.0, (cx_px + 1.0) / f)
    for m in prange(m_count):
        ox, oy, yaw, zc = cams[m, 0], cams[m, 1], cams[m, 2], cams[m, 3]
        b, k, me = slot[m], scene[m], owner[m]
        cyaw, syaw = math.cos(yaw), math.sin(yaw)
        # This world's moving shapes in W: walkers' parts, then the robots' (empty disc: unseen).
        dyn_e = np.empty((n_dp, n_e, 3))
        dyn_b = np.zeros((n_dp, 3))
        dyn_z = np.empty((n_dp, 2))
        for i in range(n_w):
            for q in range(n_pw):
                j = i * n_pw + q
                dyn_z[j] = walker_z[q]
                if walker_present[b, i]:
                    px, py, ph = walker_pose[b, i, 0], walker_pose[b, i, 1], walker_pose[b, i, 2]
                    _place_polygon(walker_edges[q], walker_bound[q], px, py, ph, dyn_e[j], dyn_b[j])
        for i in range(n_r):
            for q in range(n_pr):
                j = n_w * n_pw + i * n_pr + q
                dyn_z[j] = robot_z[i, q]
                if i != me and robot_bound[i, q, 2] > 0.0:
                    px, py, ph = robot_pose[b, i, 0], robot_pose[b, i, 1], robot_pose[b, i, 2]
                    _place_polygon(robot_edges[i, q], robot_bound[i, q], px, py, ph, dyn_e[j],
                                   dyn_b[j])  # fmt: skip
        dyn_c = np.zeros((n_r * n_qr, 5))
        for i in range(n_r):
            if i == me:
                continue
            c, s = math.cos(robot_pose[b, i, 2]), math.sin(robot_pose[b, i, 2])
            for q in range(n_qr):
                lc = robot_circles[i, q]
                j = i * n_qr + q
                dyn_c[j, 0] = robot_pose[b, i, 0] + c * lc[0] - s * lc[1]
                dyn_c[j, 1] = robot_pose[b, i, 1] + s * lc[0] + c * lc[1]
                dyn_c[j, 2], dyn_c[j, 3], dyn_c[j, 4] = lc[2], lc[3], lc[4]
        # Per shape (static polygons, moving polygons, static circles, moving circles): the
        # columns it can cover.
        u_lo = np.empty(total, np.int64)
        u_hi = np.empty(total, np.int64)
        for i in range(total):
            if i < n_sp:
                bx, by, br = static_bound[k, i, 0], static_bound[k, i, 1], static_bound[k, i, 2]
            elif i < n_sp + n_dp:
                j = i - n_sp
                bx, by, br = dyn_b[j, 0], dyn_b[j, 1], dyn_b[j, 2]
            elif i < n_sp + n_dp + n_sc:
                sc = static_circles[k, i - n_sp - n_dp]
                bx, by, br = sc[0], sc[1], sc[2]
            else:
                dc = dyn_c[i - n_sp - n_dp - n_sc]
                bx, by, br = dc[0], dc[1], dc[2]
            if br <= 0.0 or math.hypot(bx - ox, by - oy) - br > reach:
                u_lo[i], u_hi[i] = 1, 0
            else:
                u_lo[i], u_hi[i] = _column_range(ox, oy, yaw, bx, by, br, cx_px, f, width, half_fov)
        c_in = np.empty(_MAX_CAND)
        c_out = np.empty(_MAX_CAND)
        c_zlo = np.empty(_MAX_CAND)
        c_zhi = np.empty(_MAX_CAND)
        for u in range(width):
            # The column's horizontal direction, scaled so that the ray parameter is the depth.
            lx, ly = 1.0, -(u - cx_px) / f
            dx, dy = cyaw * lx - syaw * ly, syaw * lx + cyaw * ly
            n = 0
            for i in range(total):
                if u < u_lo[i] or u > u_hi[i]:
                    continue
                if i < n_sp:
                    z0, z1 = _poly_interval(ox, oy, dx, dy, static_edges[k, i])
                    zlo, zhi = static_z[k, i, 0], static_z[k, i, 1]
                elif i < n_sp + n_dp:
                    j = i - n_sp
                    z0, z1 = _poly_interval(ox, oy, dx, dy, dyn_e[j])
                    zlo, zhi = dyn_z[j, 0], dyn_z[j, 1]
                elif i < n_sp + n_dp + n_sc:
                    sc = static_circles[k, i - n_sp - n_dp]
                    z0, z1 = _circle_interval(ox, oy, dx, dy, sc[0], sc[1], sc[2])
                    zlo, zhi = sc[3], sc[4]
                else:
                    dc = dyn_c[i - n_sp - n_dp - n_sc]
                    z0, z1 = _circle_interval(ox, oy, dx, dy, dc[0], dc[1], dc[2])
                    zlo, zhi = dc[3], dc[4]
                if z0 > z1 or z1 < near or z0 > far or n >= _MAX_CAND:
                    continue
                # Insertion by entry depth: rows stop at the first candidate beyond their hit.
                p = n
                while p > 0 and c_in[p - 1] > z0:
                    c_in[p], c_out[p] = c_in[p - 1], c_out[p - 1]
                    c_zlo[p], c_zhi[p] = c_zlo[p - 1], c_zhi[p - 1]
                    p -= 1
                c_in[p], c_out[p], c_zlo[p], c_zhi[p] = z0, z1, zlo, zhi
                n += 1
            for v in range(height):
                inv = inv_slope[v]
                best = np.inf
                for q in range(n):
                    lo = max(c_in[q], near)
                    if lo >= best:
                        break
                    hi = c_out[q]
                    # Depths at which the ray's height lies inside the shape's span.
                    if inv == 0.0:
                        if zc < c_zlo[q] or zc > c_zhi[q]:
                            continue
                    else:
                        a = (c_zlo[q] - zc) * inv
                        e = (c_zhi[q] - zc) * inv
                        if a > e:
                            a, e = e, a
                        lo, hi = max(lo, a), min(hi, e)
                    if lo <= hi and lo < best:
                        best = lo
                if best <= far:
                    out[m, v, u] = best
    return out


@njit(cache=True, inline="always")
def _splitmix64(x: np.uint64) -> np.uint64:
    x = x + np.uint64(0x9E3779B97F4A7C15)
    x = (x ^ (x >> np.uint64(30))) * np.uint64(0xBF58476D1CE4E5B9)
    x = (x ^ (x >> np.uint64(27))) * np.uint64(0x94D049BB133111EB)
    return x ^ (x >> np.uint64(31))


@njit(cache=True, parallel=True)
def postprocess_depth(
    raw: np.ndarray,  # (M, H, W) float32 depth, inf where nothing
    keys: np.ndarray,  # (M,) uint64: one noise stream per image
    quantiles: np.ndarray,  # (2^16,) standard normal quantiles
    min_m: float,
    max_m: float,
    noise_std: float,
) -> tuple[np.ndarray, np.ndarray]:
    """The Diagram's ``DepthPostprocess`` on a batch: too close -> min, too far or nothing -> max,
    plus N(0, noise_std) noise, clipped to [min, max]; returns metres (float32) and the
    observation's 1/255 levels of (d - min) / (max - min) (uint8, as ``normalize_depth``).

    Noise: pixel p of image m takes the 16-bit word p % 4 of splitmix64(key_m ^ (p // 4) * C)
    as the index of its normal quantile."""
    m_count, h, w = raw.shape
    n_px = h * w
    flat = raw.reshape(m_count, n_px)
    out = np.empty((m_count, n_px), np.float32)
    levels = np.empty((m_count, n_px), np.uint8)
    lo32, span32 = np.float32(min_m), np.float32(max_m - min_m)
    for m in prange(m_count):
        row, o = flat[m], out[m]
        for p in range(n_px):
            d = row[p]
            o[p] = max_m if not d <= max_m else max(d, min_m)  # inf, NaN, beyond range -> max
        if noise_std > 0.0:
            key = keys[m]
            for p0 in range(0, n_px, 4):
                word = _splitmix64(key ^ (np.uint64(p0 // 4) * np.uint64(0xD1B54A32D192ED03)))
                for j in range(min(4, n_px - p0)):
                    z = quantiles[(word >> np.uint64(16 * j)) & np.uint64(0xFFFF)]
                    o[p0 + j] = o[p0 + j] + np.float32(noise_std * z)
        lv = levels[m]
        for p in range(n_px):
            d32 = min(max(o[p], lo32), np.float32(max_m))
            o[p] = d32
            # normalize_depth's arithmetic in float32, rounded half to even like np.round.
            lv[p] = np.uint8(np.rint((d32 - lo32) / span32 * np.float32(255.0)))
    return out.reshape(m_count, h, w), levels.reshape(m_count, h, w)
