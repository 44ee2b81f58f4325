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


OUTCOME_MARK = {"goal": ("*", "reached the goal"), "collision": ("X", "collision"),
                "timeout": ("s", "timeout")}  # fmt: skip
RECENT_S = 3.0  # walkers' last seconds drawn before the outcome


def plot_trajectories(
    static_map: tuple[np.ndarray, np.ndarray],
    episodes: list,
    path: str | Path,
    title: str = "",
    labels: list[str] | None = None,
) -> Path:
    """Top-down PNG that explains an outcome: walls (grey); every walker where it stood when
    robot 0's episode ended (a red disc of the leg contact radius), its last ``RECENT_S``
    seconds before that (red) and its whole path (faint); each robot's path, coloured by time for
    a single robot in a single episode (else one colour per robot or episode label), its start
    (o), goal (green ring) and outcome where it ended (X collision, * goal, square timeout)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(8, 6), dpi=110)
    draw_trajectories(fig, ax, static_map, episodes, title, labels)
    return _save(fig, path)


def draw_trajectories(fig, ax, static_map, episodes: list, title: str = "",
                      labels: list[str] | None = None) -> None:  # fmt: skip
    """What :func:`plot_trajectories` draws, on the axes ``ax`` of ``fig``."""
    from matplotlib.collections import LineCollection
    from matplotlib.patches import Circle

    from crowdsteer.world.crowd import CONTACT_RADIUS_M

    draw_static_map(ax, static_map)
    xs, ys = [], []
    by_time = len(episodes) == 1 and episodes[0].robot_states.shape[1] == 1 and not labels
    for e_i, ep in enumerate(episodes):
        k_end = min(ep.robot_states.shape[0] - 1, int(round(ep.outcome_times_s[0] / ep.dt)))
        recent = max(0, k_end - int(round(RECENT_S / ep.dt)))
        for j in range(ep.agents.shape[1]):
            present = ep.agents[:, j, 4] > 0.5
            for a in present_runs(ep.agents[:, j, :2], present):
                ax.plot(a[:, 0], a[:, 1], color="#cc4444", alpha=0.12, lw=0.8)
                xs += list(a[:, 0])
                ys += list(a[:, 1])
            for a in present_runs(ep.agents[recent : k_end + 1, j, :2],
                                  present[recent : k_end + 1]):  # fmt: skip
                ax.plot(a[:, 0], a[:, 1], color="#cc4444", alpha=0.6, lw=1.4)
            if present[k_end]:
                ax.add_patch(Circle(ep.agents[k_end, j, :2], CONTACT_RADIUS_M, color="#cc4444",
                                    alpha=0.8, zorder=3))  # fmt: skip
        for r in range(ep.robot_states.shape[1]):
            traj = ep.robot_states[:, r, :2]
            color = ROBOT_COLORS[(e_i if labels else r) % len(ROBOT_COLORS)]
            label = (labels[e_i] if labels else f"robot {r}") if r == 0 or not labels else None
            if by_time:
                t = np.arange(len(traj)) * ep.dt
                seg = np.stack([traj[:-1], traj[1:]], axis=1)
                lc = LineCollection(seg, cmap="viridis", lw=2.5, zorder=4)
                lc.set_array(t[:-1])
                ax.add_collection(lc)
                fig.colorbar(lc, ax=ax, label="time (s)", shrink=0.8)
                color = "#1f1f1f"
            else:
                ax.plot(traj[:, 0], traj[:, 1], color=color, lw=2, label=label, zorder=4)
            ax.plot(*traj[0], "o", color=color, zorder=5)
            ax.plot(*ep.goals[r], "o", ms=14, mfc="none", mec="#2a9d4b", mew=2.5, zorder=5)
            mark, what = OUTCOME_MARK.get(ep.outcomes[r], ("d", ep.outcomes[r]))
            end = ep.robot_states[min(len(traj) - 1, int(round(ep.outcome_times_s[r] / ep.dt))),
                                  r, :2]  # fmt: skip
            ax.plot(
                *end,
                mark,
                ms=13,
                color=color,
                mec="k",
                zorder=6,
                label=f"{what} at {ep.outcome_times_s[r]:.1f} s" if by_time else None,
            )
            xs += list(traj[:, 0]) + [ep.goals[r][0]]
            ys += list(traj[:, 1]) + [ep.goals[r][1]]
    if any(ep.agents.shape[1] for ep in episodes):
        ax.plot([], [], color="#cc4444", lw=1.4, marker="o", ms=6,
                label=f"walkers: last {RECENT_S:g} s, disc where they stood")  # fmt: skip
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


def plot_episode_panels(
    static_map: tuple[np.ndarray, np.ndarray],
    episodes: list,
    path: str | Path,
    title: str,
    labels: list[str],
) -> Path:
    """One panel per episode (side by side), each with that episode's walkers, robot path,
    outcome and a legend: :func:`plot_trajectories` of one episode per panel."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    n = len(episodes)
    fig, axes = plt.subplots(1, n, figsize=(6 * n, 5.5), dpi=100, squeeze=False)
    for ax, ep, label in zip(axes[0], episodes, labels, strict=True):
        draw_trajectories(fig, ax, static_map, [ep], label)
    fig.suptitle(title)
    return _save(fig, path)


def _save(fig, path: str | Path) -> Path:
    """Write ``fig`` to ``path`` (folders made) and close it."""
    import matplotlib.pyplot as plt

    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)
    return path


GOAL_RGBA = (0.9, 0.1, 0.8, 1.0)  # magenta: no robot, wall or walker has it
TRAIL_RGBA = (0.0, 0.85, 0.9, 1.0)  # cyan dots: the robot's path so far


def decorate_replay(world, result, robot: int = 0, every: int = 2) -> None:
    """Make the recorded replay readable: the goal marked (a magenta disc and post), the robot's
    path drawn as it goes (cyan dots that appear at their time in the animation), and a camera
    that frames the whole scene from above at an angle instead of Meshcat's default view from
    inside it. Call after ``run_episode(..., record_meshcat=True)``, before writing the HTML."""
    from pydrake.geometry import Cylinder, Rgba, Sphere
    from pydrake.math import RigidTransform

    meshcat, vis = world.meshcat, world.visualizer
    if meshcat is None or vis is None:
        return
    meshcat.Delete("/replay")
    g = result.goals[robot]
    meshcat.SetObject("/replay/goal", Cylinder(0.3, 0.03), Rgba(*GOAL_RGBA))
    meshcat.SetTransform("/replay/goal", RigidTransform([g[0], g[1], 0.015]))
    meshcat.SetObject("/replay/goal_post", Cylinder(0.06, 1.6), Rgba(*GOAL_RGBA))
    meshcat.SetTransform("/replay/goal_post", RigidTransform([g[0], g[1], 0.8]))
    anim = vis.get_mutable_recording()
    fps = anim.frames_per_second()
    xy = result.robot_states[:, robot, :2]
    for k in range(0, len(xy), every):
        path = f"/replay/trail/{k}"
        meshcat.SetObject(path, Sphere(0.09), Rgba(*TRAIL_RGBA))
        meshcat.SetTransform(path, RigidTransform([xy[k, 0], xy[k, 1], 0.09]))
        anim.SetProperty(0, path, "visible", False)
        anim.SetProperty(max(1, int(round(k * result.dt * fps))), path, "visible", True)
    vis.PublishRecording()
    rects, circles = world.static_map
    pts = [xy, result.goals]
    if len(rects):
        r = np.hypot(rects[:, 3], rects[:, 4])[:, None]
        pts += [rects[:, :2] - r, rects[:, :2] + r]
    pts = np.vstack(pts)
    lo, hi = np.percentile(pts, 2, axis=0), np.percentile(pts, 98, axis=0)
    c, span = (lo + hi) / 2, float(max(hi - lo).max()) + 2.0
    meshcat.SetCameraPose(np.array([c[0], c[1] - 0.45 * span, 0.6 * span]),
                          np.array([c[0], c[1], 0.0]))  # fmt: skip


def make_meshcat():
    """A Meshcat server bound to localhost only (never all interfaces).

    Drake's "Meshcat listening for connections" INFO line is held back (it broke progress
    bars; a caller that serves a live view prints ``web_url()`` itself)."""
    import logging

    from pydrake.geometry import Meshcat, MeshcatParams

    params = MeshcatParams()
    params.host = "localhost"
    log = logging.getLogger("drake")
    level = log.level
    log.setLevel(max(level, logging.WARNING))
    try:
        return Meshcat(params)
    finally:
        log.setLevel(level)


def write_meshcat_html(meshcat, path: str | Path) -> Path:
    """Save the published recording as one self-contained HTML file."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(meshcat.StaticHtml())
    return path
