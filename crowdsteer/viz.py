"""Pictures: top-down trajectory plots (PNG) and self-contained Meshcat HTML replays."""

from __future__ import annotations

from pathlib import Path

import numpy as np

ROBOT_COLORS = ("#1f5fbf", "#d9822b", "#2a9d4b", "#9b3fbf", "#c0392b", "#16a0a0")


def present_runs(xy: np.ndarray, present: np.ndarray) -> list[np.ndarray]:
    """The unbroken runs (each (n, 2)) of an agent's positions while present: a recorded-crowd
    slot serves several people one after another, and one line through all of them would draw
    someone walking from the end of one track to the start of the next."""
    present = np.asarray(present, bool)
    edges = np.flatnonzero(np.diff(np.concatenate([[0], present.astype(int), [0]])))
    return [np.asarray(xy)[a:b] for a, b in zip(edges[::2], edges[1::2], strict=True)]


def draw_static_map(ax, static_map: tuple[np.ndarray, np.ndarray]) -> None:
    """Walls and obstacles (grey) of a static footprint onto matplotlib axes."""
    from matplotlib.patches import Circle, Polygon

    rects, circles = static_map
    for cx, cy, yaw, hx, hy in rects:
        c, s = np.cos(yaw), np.sin(yaw)
        corners = np.array([[-hx, -hy], [hx, -hy], [hx, hy], [-hx, hy]])
        pts = corners @ np.array([[c, s], [-s, c]]) + [cx, cy]
        ax.add_patch(Polygon(pts, closed=True, color="#888888"))
    for cx, cy, r in circles:
        ax.add_patch(Circle((cx, cy), r, color="#888888"))


def plot_trajectories(
    static_map: tuple[np.ndarray, np.ndarray],
    episodes: list,
    path: str | Path,
    title: str = "",
    labels: list[str] | None = None,
) -> Path:
    """Top-down PNG: walls (grey), robot paths (colour per robot or per episode label),
    pedestrian paths (faded), starts (o) and goals (*)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(8, 6), dpi=110)
    draw_static_map(ax, static_map)
    xs, ys = [], []
    for e_i, ep in enumerate(episodes):
        for j in range(ep.agents.shape[1]):
            for a in present_runs(ep.agents[:, j, :2], ep.agents[:, j, 4] > 0.5):
                ax.plot(a[:, 0], a[:, 1], color="#cc4444", alpha=0.25, lw=1)
                xs += list(a[:, 0])
                ys += list(a[:, 1])
        for r in range(ep.robot_states.shape[1]):
            traj = ep.robot_states[:, r, :2]
            color = ROBOT_COLORS[(e_i if labels else r) % len(ROBOT_COLORS)]
            label = (labels[e_i] if labels else f"robot {r}") if r == 0 or not labels else None
            ax.plot(traj[:, 0], traj[:, 1], color=color, lw=2, label=label)
            ax.plot(*traj[0], "o", color=color)
            ax.plot(*ep.goals[r], "*", color=color, ms=14, mec="k")
            xs += list(traj[:, 0]) + [ep.goals[r][0]]
            ys += list(traj[:, 1]) + [ep.goals[r][1]]
    if xs:
        pad = 1.5
        ax.set_xlim(min(xs) - pad, max(xs) + pad)
        ax.set_ylim(min(ys) - pad, max(ys) + pad)
    ax.set_aspect("equal")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_title(title)
    ax.grid(alpha=0.3)
    ax.legend(loc="best", fontsize=8)
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)
    return path


def make_meshcat():
    """A Meshcat server bound to localhost only (never all interfaces)."""
    from pydrake.geometry import Meshcat, MeshcatParams

    params = MeshcatParams()
    params.host = "localhost"
    return Meshcat(params)


def write_meshcat_html(meshcat, path: str | Path) -> Path:
    """Save the published recording as one self-contained HTML file."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(meshcat.StaticHtml())
    return path
