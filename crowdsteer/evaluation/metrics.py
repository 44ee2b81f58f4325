"""Episode metrics (pure functions of recorded trajectories) and their aggregation with 95% CIs.

Definitions (all in W, metres, seconds, radians; ``states`` (T+1, 5) rows x, y, yaw, v, w at
every control step of period ``dt``):
- Failed episodes are measured until the collision, or until the robot is *stuck*: from the first
  time after which it never again leaves a disc of ``STUCK_RADIUS_M`` around its position for
  the rest of the episode, provided that lasts at least ``STUCK_WINDOW_S`` (the paper's
  "indefinite oscillation"). Successful episodes until the goal.
- Oscillations: sign reversals of the heading rate w_t = wrap(yaw_{t+1} - yaw_t) / dt, counted
  over the steps where |w| > ``OSC_THRESHOLD_RAD_S`` (0.1 rad/s) only, so that a turn-rate
  reversal counts even though an acceleration-limited w passes through small values, and
  jitter around 0 does not count.
- Social zones (centre-to-centre distance to the nearest pedestrian): intimate < 0.45 m,
  personal 0.45-1.2 m; fractions of the measured steps.
- Freezing: time with v < 0.01 m/s and |w| < 0.01 rad/s before the end of the measurement.
- SPL = success x l / max(l, L), l the shortest collision-free path (A* on a 5 cm grid of the
  static map, then line-of-sight smoothing; the grid overestimates l by ~2% around corners, so a
  near-optimal path can score 1.0).
- Cumulative heading change: sum |wrap(yaw_{t+1} - yaw_t)|. Path irregularity: mean over steps
  of |wrap(yaw - bearing to the goal)|. Jerk: mean |third finite difference of position| / dt^3.

Intervals (``aggregate``): Wilson 95% intervals for the rates; Student-t 95% intervals of the
mean for the other metrics, clamped to the metric's range (``RANGES``: fractions and SPL in
[0, 1], path irregularity in [0, pi], every other metric >= 0), so that two episodes never give
a path length of [-65, 83] m.
"""

from __future__ import annotations

import math

import numpy as np

from crowdsteer.world.geometry import wrap_angle

STUCK_RADIUS_M = 0.25
STUCK_WINDOW_S = 10.0
OSC_THRESHOLD_RAD_S = 0.1
INTIMATE_M = 0.45
PERSONAL_M = 1.2
FREEZE_V, FREEZE_W = 0.01, 0.01


def stuck_step(xy: np.ndarray, dt: float) -> int | None:
    """First step from which the robot stays within STUCK_RADIUS_M until the end (>= window)."""
    n = len(xy)
    window = int(round(STUCK_WINDOW_S / dt))
    if n <= window:
        return None
    # Walk back from the end: the largest suffix that stays near its first point.
    best = None
    for k in range(n - window - 1, -1, -1):
        if np.all(np.linalg.norm(xy[k:] - xy[k], axis=1) <= STUCK_RADIUS_M):
            best = k
        else:
            break
    return best


def measured_steps(states: np.ndarray, outcome: str, end_time_s: float, dt: float) -> int:
    """Number of control steps counted by the metrics (see module docstring)."""
    end = min(int(round(end_time_s / dt)), len(states) - 1)
    if outcome != "goal":
        k = stuck_step(states[: end + 1, :2], dt)
        if k is not None:
            end = k
    return end


def path_length(xy: np.ndarray) -> float:
    return float(np.sum(np.linalg.norm(np.diff(xy, axis=0), axis=1))) if len(xy) > 1 else 0.0


def oscillations(w: np.ndarray, threshold: float = OSC_THRESHOLD_RAD_S) -> int:
    """Sign changes between consecutive samples of ``w`` whose magnitude exceeds ``threshold``."""
    w = np.asarray(w, float)
    sig = np.sign(w[np.abs(w) > threshold])
    return int(np.sum(sig[1:] != sig[:-1]))


def heading_rate(yaw: np.ndarray, dt: float) -> np.ndarray:
    return np.asarray(wrap_angle(np.diff(np.asarray(yaw, float))), float) / dt


def cumulative_heading_change(yaw: np.ndarray) -> float:
    return float(np.sum(np.abs(wrap_angle(np.diff(yaw))))) if len(yaw) > 1 else 0.0


def path_irregularity(states: np.ndarray, goal: np.ndarray) -> float:
    if len(states) == 0:
        return 0.0
    bearing = np.arctan2(goal[1] - states[:, 1], goal[0] - states[:, 0])
    return float(np.mean(np.abs(wrap_angle(states[:, 2] - bearing))))


def mean_jerk(xy: np.ndarray, dt: float) -> float:
    if len(xy) < 4:
        return 0.0
    d3 = np.diff(xy, n=3, axis=0) / dt**3
    return float(np.mean(np.linalg.norm(d3, axis=1)))


def freezing_time(states: np.ndarray, dt: float) -> float:
    """Seconds spent (nearly) motionless, not counting the first step (the robot starts at rest)."""
    s = states[1:]
    frozen = (np.abs(s[:, 3]) < FREEZE_V) & (np.abs(s[:, 4]) < FREEZE_W)
    return float(np.sum(frozen) * dt)


def pedestrian_distances(xy: np.ndarray, agents: np.ndarray) -> np.ndarray:
    """Per step, centre-to-centre distance to the nearest present pedestrian (inf if none)."""
    out = np.full(len(xy), np.inf)
    if agents.ndim != 3 or agents.shape[1] == 0:
        return out
    for t in range(len(xy)):
        a = agents[t]
        a = a[a[:, 4] > 0.5]
        if len(a):
            out[t] = float(np.min(np.linalg.norm(a[:, :2] - xy[t], axis=1)))
    return out


def spl(success: bool, shortest_m: float, length_m: float) -> float:
    if not success or not np.isfinite(shortest_m):
        return 0.0
    return float(shortest_m / max(shortest_m, length_m, 1e-9))


def episode_metrics(
    states: np.ndarray,
    agents: np.ndarray,
    outcome: str,
    end_time_s: float,
    dt: float,
    goal: np.ndarray,
    shortest_m: float = math.inf,
) -> dict[str, float]:
    """All per-episode metrics of one robot (see the module docstring for definitions)."""
    end = measured_steps(states, outcome, end_time_s, dt)
    s = states[: end + 1]
    a = agents[: end + 1] if agents.ndim == 3 else agents
    length = path_length(s[:, :2])
    time_s = end * dt
    ped = pedestrian_distances(s[:, :2], a)
    finite = np.isfinite(ped)
    return {
        "success": float(outcome == "goal"),
        "collision": float(outcome == "collision"),
        "timeout": float(outcome == "timeout"),
        "path_length_m": length,
        "time_s": time_s,
        "avg_velocity_m_s": length / time_s if time_s > 0 else 0.0,
        "oscillations": float(oscillations(heading_rate(s[:, 2], dt))),
        "min_ped_distance_m": float(np.min(ped)) if finite.any() else math.nan,
        "intimate_frac": float(np.mean(ped < INTIMATE_M)) if finite.any() else math.nan,
        "personal_frac": float(np.mean((ped >= INTIMATE_M) & (ped < PERSONAL_M)))
        if finite.any()
        else math.nan,
        "spl": spl(outcome == "goal", shortest_m, length),
        "heading_change_rad": cumulative_heading_change(s[:, 2]),
        "path_irregularity_rad": path_irregularity(s, goal),
        "mean_jerk_m_s3": mean_jerk(s[:, :2], dt),
        "freezing_time_s": freezing_time(s, dt),
    }


# Summary keys: rates are named after the issue (success_rate, ...), the rest keep their names.
RATE_KEYS = {"success": "success_rate", "collision": "collision_rate", "timeout": "timeout_rate"}


def wilson_interval(k: float, n: int, z: float = 1.959964) -> tuple[float, float]:
    if n == 0:
        return (math.nan, math.nan)
    p = k / n
    den = 1 + z * z / n
    centre = (p + z * z / (2 * n)) / den
    half = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / den
    return (max(0.0, centre - half), min(1.0, centre + half))


def sign_test_p(a_only: int, b_only: int) -> float:
    """Exact two-sided binomial (p = 1/2) test on the discordant pairs of a paired comparison:
    ``a_only`` episodes only A succeeded in, ``b_only`` only B."""
    n = a_only + b_only
    if n == 0:
        return 1.0
    k = min(a_only, b_only)
    return min(1.0, 2 * sum(math.comb(n, i) for i in range(k + 1)) / 2**n)


def mean_interval(x: np.ndarray) -> tuple[float, float]:
    """Student-t 95% interval of the mean; a single value gives (x, x)."""
    from scipy import stats

    n = len(x)
    if n == 0:
        return (math.nan, math.nan)
    m = float(np.mean(x))
    if n == 1:
        return (m, m)
    half = float(stats.t.ppf(0.975, n - 1) * np.std(x, ddof=1) / math.sqrt(n))
    return (m - half, m + half)


# Metric -> (lowest, highest) value it can take; metrics not named here are >= 0.
RANGES = {"intimate_frac": (0.0, 1.0), "personal_frac": (0.0, 1.0), "spl": (0.0, 1.0),
          "path_irregularity_rad": (0.0, math.pi)}  # fmt: skip


def clamped(interval: tuple[float, float], key: str) -> tuple[float, float]:
    """``interval`` cut to the range metric ``key`` can take (``RANGES``)."""
    lo, hi = RANGES.get(key, (0.0, math.inf))
    a, b = interval
    if not (math.isfinite(a) and math.isfinite(b)):
        return interval
    return (min(max(a, lo), hi), min(max(b, lo), hi))


def aggregate(rows: list[dict[str, float]]) -> dict[str, dict]:
    """metric -> {"mean", "ci95": [lo, hi], "n"}; NaN entries (e.g. no pedestrians) are skipped."""
    out: dict[str, dict] = {}
    if not rows:
        return out
    for key in rows[0]:
        vals = np.array([r[key] for r in rows], float)
        vals = vals[np.isfinite(vals)]
        name = RATE_KEYS.get(key, key)
        if key in RATE_KEYS:
            lo, hi = wilson_interval(float(vals.sum()), len(vals))
        else:
            lo, hi = clamped(mean_interval(vals), key)
        mean = float(np.mean(vals)) if len(vals) else math.nan
        out[name] = {"mean": _r(mean), "ci95": [_r(lo), _r(hi)], "n": int(len(vals))}
    return out


def _r(x: float) -> float | None:
    return None if not np.isfinite(x) else round(float(x), 4)
