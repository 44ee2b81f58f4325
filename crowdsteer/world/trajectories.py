"""Recorded pedestrian trajectories in the ETH/UCY text format, smoothly interpolated.

Format: one observation per line, whitespace separated, ``frame_id ped_id x y`` (metres).
Consecutive frame ids (the smallest id step in the file) are ``frame_period_s`` apart (0.4 s in
ETH/UCY). A pedestrian whose rows skip frames leaves and re-enters: each unbroken run of frames is
one *appearance*, interpolated with a cubic Hermite (Catmull-Rom) spline that passes exactly
through the recorded points.

Repairs (documented and tested): blank lines and ``#`` comments are ignored; a row repeated with
the same coordinates is dropped. Everything else that is wrong is a TrajectoryError naming the file,
the line and the reason.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from crowdsteer.errors import InputError

MAX_ABS_COORD_M = 1.0e4


class TrajectoryError(InputError):
    """A trajectory file that cannot be used; the message names file, line and reason."""


@dataclass(frozen=True)
class Appearance:
    """One unbroken run of a pedestrian: sample times (s) and positions (m)."""

    ped_id: float
    t: np.ndarray  # (M,)
    xy: np.ndarray  # (M, 2)
    tan: np.ndarray | None = None  # (M, 2) Catmull-Rom tangents, m/s (computed once)

    def __post_init__(self) -> None:
        if self.tan is None and self.t.shape[0] > 1:
            object.__setattr__(self, "tan", _tangents(self.xy, self.t))

    @property
    def start(self) -> float:
        return float(self.t[0])

    @property
    def end(self) -> float:
        return float(self.t[-1])


def parse_eth_ucy(path: str | Path) -> np.ndarray:
    """Rows (N, 4) of frame, ped, x, y from ``path``; TrajectoryError on any defect."""
    path = Path(path)
    try:
        text = path.read_text()
    except (OSError, UnicodeDecodeError) as exc:
        raise TrajectoryError(f"{path}: cannot read trajectory file: {exc}") from None
    rows: list[tuple[float, float, float, float]] = []
    for lineno, line in enumerate(text.splitlines(), start=1):
        line = line.split("#", 1)[0].strip()
        if not line:
            continue
        fields = line.replace(",", " ").split()
        if len(fields) != 4:
            raise TrajectoryError(
                f"{path}:{lineno}: expected 4 fields 'frame_id ped_id x y', got {len(fields)}"
            )
        try:
            vals = tuple(float(f) for f in fields)
        except ValueError:
            raise TrajectoryError(f"{path}:{lineno}: non-numeric field in '{line}'") from None
        if not all(np.isfinite(vals)):
            raise TrajectoryError(f"{path}:{lineno}: non-finite value in '{line}'")
        if abs(vals[2]) > MAX_ABS_COORD_M or abs(vals[3]) > MAX_ABS_COORD_M:
            raise TrajectoryError(
                f"{path}:{lineno}: coordinate beyond +-{MAX_ABS_COORD_M:g} m in '{line}'"
            )
        rows.append(vals)  # type: ignore[arg-type]
    if not rows:
        raise TrajectoryError(f"{path}: no trajectory rows (empty file?)")
    data = np.array(rows)
    # Duplicated (frame, ped): identical rows are dropped, conflicting ones are an error.
    key = data[:, :2]
    _, first, counts = np.unique(key, axis=0, return_index=True, return_counts=True)
    if np.any(counts > 1):
        for k in np.nonzero(counts > 1)[0]:
            same = np.all(key == key[first[k]], axis=1)
            if not np.allclose(data[same, 2:], data[first[k], 2:]):
                f, p = key[first[k]]
                raise TrajectoryError(
                    f"{path}: pedestrian {p:g} has two different positions in frame {f:g}"
                )
        data = data[np.sort(first)]
    return data


def split_appearances(
    data: np.ndarray, frame_period_s: float, source: str = "trajectories"
) -> list[Appearance]:
    """Cut rows into appearances; times start at 0 for the file's first frame."""
    frames = np.unique(data[:, 0])
    steps = np.diff(frames)
    if steps.size and np.any(steps <= 0):
        raise TrajectoryError(f"{source}: frame ids are not increasing")
    frame_step = float(steps.min()) if steps.size else 1.0
    out = []
    for ped in np.unique(data[:, 1]):
        rows = data[data[:, 1] == ped]
        rows = rows[np.argsort(rows[:, 0])]
        k = np.rint((rows[:, 0] - frames[0]) / frame_step)
        breaks = np.nonzero(np.diff(k) > 1)[0] + 1
        for chunk_k, chunk in zip(np.split(k, breaks), np.split(rows, breaks), strict=True):
            out.append(Appearance(float(ped), chunk_k * frame_period_s, chunk[:, 2:4].copy()))
    out.sort(key=lambda a: (a.start, a.ped_id))
    return out


def hermite_eval(app: Appearance, t: float) -> tuple[np.ndarray, np.ndarray]:
    """Position (2,) and velocity (2,) of an appearance at time ``t`` (clamped to its span)."""
    ts, xy = app.t, app.xy
    m = ts.shape[0]
    if m == 1:
        return xy[0].copy(), np.zeros(2)
    t = float(np.clip(t, ts[0], ts[-1]))
    i = int(np.clip(np.searchsorted(ts, t, side="right") - 1, 0, m - 2))
    h = ts[i + 1] - ts[i]
    tan = app.tan
    s = (t - ts[i]) / h
    h00, h10 = 2 * s**3 - 3 * s**2 + 1, s**3 - 2 * s**2 + s
    h01, h11 = -2 * s**3 + 3 * s**2, s**3 - s**2
    p = h00 * xy[i] + h10 * h * tan[i] + h01 * xy[i + 1] + h11 * h * tan[i + 1]
    d00, d10 = (6 * s**2 - 6 * s) / h, 3 * s**2 - 4 * s + 1
    d01, d11 = (-6 * s**2 + 6 * s) / h, 3 * s**2 - 2 * s
    v = d00 * xy[i] + d10 * tan[i] + d01 * xy[i + 1] + d11 * tan[i + 1]
    return p, v


def _tangents(xy: np.ndarray, ts: np.ndarray) -> np.ndarray:
    """Catmull-Rom tangents: central differences inside, one-sided at the ends (m/s)."""
    tan = np.empty_like(xy)
    tan[1:-1] = (xy[2:] - xy[:-2]) / (ts[2:] - ts[:-2])[:, None]
    tan[0] = (xy[1] - xy[0]) / (ts[1] - ts[0])
    tan[-1] = (xy[-1] - xy[-2]) / (ts[-1] - ts[-2])
    return tan


def assign_slots(apps: list[Appearance], frame_period_s: float) -> list[list[int]]:
    """Greedy interval colouring: appearance indices per slot, none overlapping in time.

    The number of slots is the largest number of pedestrians present at once.
    """
    slot_end: list[float] = []
    slots: list[list[int]] = []
    for i, app in enumerate(apps):
        for s, end in enumerate(slot_end):
            if end < app.start:
                slots[s].append(i)
                slot_end[s] = app.end + frame_period_s
                break
        else:
            slots.append([i])
            slot_end.append(app.end + frame_period_s)
    return slots


@dataclass
class RecordedCrowdData:
    """A parsed trajectory file, ready to be sampled at any time."""

    source: str
    frame_period_s: float
    appearances: list[Appearance]
    slots: list[list[int]]
    _index: list | None = None

    @staticmethod
    def load(path: str | Path, frame_period_s: float = 0.4) -> RecordedCrowdData:
        if frame_period_s <= 0:
            raise TrajectoryError(f"{path}: frame_period_s must be > 0")
        apps = split_appearances(parse_eth_ucy(path), frame_period_s, str(path))
        return RecordedCrowdData(
            str(path), frame_period_s, apps, assign_slots(apps, frame_period_s)
        )

    @property
    def duration_s(self) -> float:
        return max(a.end for a in self.appearances)

    @property
    def num_slots(self) -> int:
        return len(self.slots)

    def sample(self, t: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Positions (S, 2), velocities (S, 2) and presence (S,) of every slot at time ``t``."""
        n = self.num_slots
        pos, vel, present = np.zeros((n, 2)), np.zeros((n, 2)), np.zeros(n, bool)
        for s, (members, starts, ends) in enumerate(self._slot_index()):
            # Appearances in a slot are disjoint and sorted by start: the candidate is the last
            # one that started by t.
            k = int(np.searchsorted(starts, t, side="right")) - 1
            if k >= 0 and t <= ends[k]:
                pos[s], vel[s] = hermite_eval(self.appearances[members[k]], t)
                present[s] = True
        return pos, vel, present

    def _slot_index(self) -> list[tuple[list[int], np.ndarray, np.ndarray]]:
        if self._index is None:
            self._index = []
            for members in self.slots:
                apps = [self.appearances[i] for i in members]
                starts = np.array([a.start for a in apps])
                # A single sample is shown for one frame period.
                ends = np.array(
                    [a.end + (self.frame_period_s if a.t.size == 1 else 0.0) for a in apps]
                )
                self._index.append((members, starts, ends))
        return self._index

    def all_points(self) -> np.ndarray:
        """Every recorded position (N, 2), for placing the recording in a world."""
        return np.concatenate([a.xy for a in self.appearances])


def busiest_cell(points: np.ndarray, cell_m: float = 2.0) -> np.ndarray:
    """Centre (2,) of the ``cell_m`` square grid cell holding the most recorded positions."""
    pts = np.asarray(points, float).reshape(-1, 2)
    if len(pts) == 0:
        return np.zeros(2)
    ij = np.floor(pts / cell_m).astype(np.int64)
    cells, counts = np.unique(ij, axis=0, return_counts=True)
    return (cells[int(np.argmax(counts))] + 0.5) * cell_m
