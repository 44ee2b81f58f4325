"""Scenario files: YAML loaded safely into typed, validated dataclasses.

Every error is a ScenarioError whose message names the file, the field (dotted path) and the
reason. Numbers that the scenario randomizes per episode are written either as a number or as a
``[low, high]`` pair (uniform draw from the episode's seed).
"""

from __future__ import annotations

import difflib
import math
from pathlib import Path
from typing import Any

from crowdsteer.errors import read_yaml
from crowdsteer.paths import data_dir, scenarios_dir, sdf_dir
from crowdsteer.world.config_fields import load_section
from crowdsteer.world.robots import PROFILES
from crowdsteer.world.scenario_types import (
    DepthSpec,
    EventsSpec,
    LidarSpec,
    LimitsSpec,
    PedestrianGroupSpec,
    Pose2,
    Range,
    RecordedCrowdSpec,
    RobotSpec,
    Scenario,
    ScenarioError,
    SensorsSpec,
)
from crowdsteer.world.sdf_check import check_world_sdf

# ---------------------------------------------------------------------------------------------
# Loading


def scenario_dir() -> Path:
    return scenarios_dir()


def list_scenarios() -> dict[str, str]:
    """Shipped scenario name -> one-line description."""
    out = {}
    for path in sorted(scenario_dir().glob("*.yaml")):
        out[path.stem] = load_scenario(path).description
    return out


def expand_scenarios(names: list[str]) -> list[str]:
    """Shipped-scenario patterns (``val-*``: the validation suite) expanded, in name order;
    names without ``*`` pass through unchanged."""
    from fnmatch import fnmatchcase

    shipped = sorted(p.stem for p in scenario_dir().glob("*.yaml"))
    out: list[str] = []
    for n in names:
        if "*" not in n:
            out.append(n)
            continue
        hits = [s for s in shipped if fnmatchcase(s, n)]
        if not hits:
            raise ScenarioError(n, "--scenarios", "no shipped scenario matches this pattern")
        out += [h for h in hits if h not in out]
    return out


def resolve_scenario(name_or_path: str) -> Path:
    """A shipped scenario's name or a path to a scenario file."""
    p = Path(name_or_path)
    if p.suffix in (".yaml", ".yml") or p.exists():
        if not p.is_file():
            raise ScenarioError(str(p), "", "scenario file not found")
        return p
    shipped = scenario_dir() / f"{name_or_path}.yaml"
    if not shipped.is_file():
        known = sorted(q.stem for q in scenario_dir().glob("*.yaml"))
        close = difflib.get_close_matches(name_or_path, known, n=3)
        hint = f"did you mean {' or '.join(repr(c) for c in close)}? " if close else ""
        raise ScenarioError(
            name_or_path,
            "",
            f"unknown scenario; {hint}`crowdsteer scenarios` lists the shipped ones",
        )
    return shipped


def load_scenario(name_or_path: str | Path, overrides: dict[str, Any] | None = None) -> Scenario:
    """Load and validate a scenario; ``overrides`` replace top-level fields before validation."""
    path = resolve_scenario(str(name_or_path))
    src = str(path)
    raw = read_yaml(path, ScenarioError)
    if not isinstance(raw, dict):
        raise ScenarioError(src, "", "the file must hold a mapping of fields")
    raw = dict(raw)
    raw.update(overrides or {})
    return FieldLoader(src, path.parent).scenario(raw)


class FieldLoader:
    def __init__(self, source: str, base: Path):
        self.src = source
        self.base = base

    def err(self, f: str, reason: str) -> ScenarioError:
        return ScenarioError(self.src, f, reason)

    # -- primitives -------------------------------------------------------------------------
    def mapping(self, v: Any, f: str, allowed: set[str], required: set[str] = frozenset()):
        if not isinstance(v, dict):
            raise self.err(f, f"expected a mapping, got {type(v).__name__}")
        for k in v:
            if not isinstance(k, str) or k not in allowed:
                raise self.err(
                    f"{f}.{k}" if f else str(k),
                    f"unknown field (allowed: {', '.join(sorted(allowed))})",
                )
        for k in required:
            if k not in v:
                raise self.err(f"{f}.{k}" if f else k, "missing required field")
        return v

    def number(
        self,
        v: Any,
        f: str,
        lo: float | None = None,
        hi: float | None = None,
        strict_lo: bool = False,
    ) -> float:
        if isinstance(v, bool) or not isinstance(v, int | float):
            raise self.err(f, f"expected a number, got {v!r}")
        x = float(v)
        if not math.isfinite(x):
            raise self.err(f, f"must be finite, got {v!r}")
        if lo is not None and (x < lo or (strict_lo and x <= lo)):
            raise self.err(f, f"must be {'>' if strict_lo else '>='} {lo:g}, got {x:g}")
        if hi is not None and x > hi:
            raise self.err(f, f"must be <= {hi:g}, got {x:g}")
        return x

    def integer(self, v: Any, f: str, lo: int = 0, hi: int = 10_000) -> int:
        if isinstance(v, bool) or not isinstance(v, int):
            raise self.err(f, f"expected an integer, got {v!r}")
        if v < lo or v > hi:
            raise self.err(f, f"must be between {lo} and {hi}, got {v}")
        return int(v)

    def boolean(self, v: Any, f: str) -> bool:
        if not isinstance(v, bool):
            raise self.err(f, f"expected true or false, got {v!r}")
        return v

    def string(self, v: Any, f: str, choices: tuple[str, ...] | None = None) -> str:
        if not isinstance(v, str) or not v.strip():
            raise self.err(f, f"expected a non-empty string, got {v!r}")
        if choices and v not in choices:
            raise self.err(f, f"must be one of {', '.join(choices)}, got {v!r}")
        return v

    def range(self, v: Any, f: str, lo: float = -1e4, hi: float = 1e4) -> Range:
        if isinstance(v, list | tuple):
            if len(v) != 2:
                raise self.err(f, f"a range is [low, high], got {len(v)} values")
            a = self.number(v[0], f"{f}[0]", lo, hi)
            b = self.number(v[1], f"{f}[1]", lo, hi)
            if a > b:
                raise self.err(f, f"range limits out of order: {a:g} > {b:g}")
            return Range(a, b)
        x = self.number(v, f, lo, hi)
        return Range(x, x)

    def point(self, v: Any, f: str) -> tuple[float, float]:
        if not isinstance(v, list | tuple) or len(v) != 2:
            raise self.err(f, f"expected a point [x, y], got {v!r}")
        return (self.number(v[0], f"{f}[0]", -1e4, 1e4), self.number(v[1], f"{f}[1]", -1e4, 1e4))

    def points(self, v: Any, f: str) -> tuple[tuple[float, float], ...]:
        if not isinstance(v, list):
            raise self.err(f, f"expected a list of points, got {type(v).__name__}")
        return tuple(self.point(p, f"{f}[{i}]") for i, p in enumerate(v))

    def path(self, v: Any, f: str, folder: str) -> Path:
        """A file relative to the scenario's folder, else to the package's ``folder``."""
        s = self.string(v, f)
        p = Path(s)
        if p.is_absolute():
            raise self.err(f, f"absolute paths are not allowed in scenario files: {s}")
        for root in (self.base, _package_path(folder)):
            c = (root / p).resolve()
            # A path may not escape the folder it is resolved against.
            if c.is_relative_to(root.resolve()) and c.is_file():
                return c
        candidates = [self.base / p, _package_path(folder) / p]
        if ".." in p.parts:
            raise self.err(f, f"path escapes the scenario's folder: {s}")
        raise self.err(f, f"file not found: {s} (looked in {', '.join(map(str, candidates))})")

    def world(self, v: Any) -> Path:
        """The world SDF, checked before Drake reads it (``world/sdf_check.py``)."""
        p = self.path(v, "world", "sdf")
        check_world_sdf(p)
        return p

    def simple(self, cls, v: Any, f: str):
        """A flat dataclass of numbers (>= 0 unless its fields declare bounds), bools and
        integers (1-100,000) with defaults."""
        return load_section(self, cls, v, f, int_bounds=(1, 100_000), float_bounds=(0.0, None))

    # -- sections ---------------------------------------------------------------------------
    def pose(self, v: Any, f: str) -> Pose2:
        v = self.mapping(v, f, {"x", "y", "yaw"}, {"x", "y"})
        return Pose2(
            self.range(v["x"], f"{f}.x"),
            self.range(v["y"], f"{f}.y"),
            self.range(v.get("yaw", 0.0), f"{f}.yaw", -10.0, 10.0),
        )

    def robot(self, v: Any, f: str) -> RobotSpec:
        v = self.mapping(
            v, f, {"profile", "start", "goal", "waypoints", "face_goal"}, {"start", "goal"}
        )
        profile = self.string(v.get("profile", "turtlebot2"), f"{f}.profile", tuple(PROFILES))
        return RobotSpec(
            profile,
            self.pose(v["start"], f"{f}.start"),
            self.pose(v["goal"], f"{f}.goal"),
            self.points(v.get("waypoints", []), f"{f}.waypoints"),
            self.boolean(v.get("face_goal", False), f"{f}.face_goal"),
        )

    def ped_group(self, v: Any, f: str) -> PedestrianGroupSpec:
        allowed = {
            "count",
            "spawn",
            "behaviour",
            "route",
            "route_jitter_m",
            "speed_mean",
            "speed_std",
            "robot_aware",
            "pairs",
            "end",
            "start_time_s",
            "layout",
            "spawn_spacing_m",
            "route_start",
        }
        v = self.mapping(v, f, allowed, {"count", "spawn"})
        spawn = self.mapping(v["spawn"], f"{f}.spawn", {"x", "y"}, {"x", "y"})
        count = self.integer(v["count"], f"{f}.count", 0, 500)
        pairs = self.integer(v.get("pairs", 0), f"{f}.pairs", 0, 250)
        if 2 * pairs > count:
            raise self.err(f"{f}.pairs", f"{pairs} pairs need {2 * pairs} people, count is {count}")
        behaviour = self.string(v.get("behaviour", "walk"), f"{f}.behaviour", ("walk", "stand"))
        route = self.points(v.get("route", []), f"{f}.route")
        if behaviour == "walk" and not route:
            raise self.err(f"{f}.route", "walking pedestrians need at least one waypoint")
        return PedestrianGroupSpec(
            count=count,
            spawn_x=self.range(spawn["x"], f"{f}.spawn.x"),
            spawn_y=self.range(spawn["y"], f"{f}.spawn.y"),
            behaviour=behaviour,
            route=route,
            route_jitter_m=self.number(v.get("route_jitter_m", 0.0), f"{f}.route_jitter_m", 0, 10),
            speed_mean=self.number(v.get("speed_mean", 1.3), f"{f}.speed_mean", 0.0, 3.0),
            speed_std=self.number(v.get("speed_std", 0.15), f"{f}.speed_std", 0.0, 1.0),
            robot_aware=self.boolean(v.get("robot_aware", False), f"{f}.robot_aware"),
            pairs=pairs,
            end=self.string(v.get("end", "stop"), f"{f}.end", ("stop", "loop")),
            start_time_s=self.range(v.get("start_time_s", 0.0), f"{f}.start_time_s", 0.0, 1e4),
            layout=self.string(v.get("layout", "random"), f"{f}.layout", ("random", "row")),
            spawn_spacing_m=self.number(
                v.get("spawn_spacing_m", 0.6), f"{f}.spawn_spacing_m", 0.6, 20.0
            ),
            route_start=self.string(
                v.get("route_start", "first"), f"{f}.route_start", ("first", "ahead")
            ),
        )

    def recorded(self, v: Any, f: str) -> RecordedCrowdSpec:
        v = self.mapping(
            v, f, {"file", "frame_period_s", "offset", "yaw_deg", "time_offset_s"}, {"file"}
        )
        return RecordedCrowdSpec(
            file=self.path(v["file"], f"{f}.file", "data"),
            frame_period_s=self.number(
                v.get("frame_period_s", 0.4), f"{f}.frame_period_s", 0.0, 10.0, strict_lo=True
            ),
            offset=self.point(v.get("offset", [0.0, 0.0]), f"{f}.offset"),
            yaw_deg=self.number(v.get("yaw_deg", 0.0), f"{f}.yaw_deg", -360.0, 360.0),
            time_offset_s=self.range(v.get("time_offset_s", 0.0), f"{f}.time_offset_s", 0.0, 1e5),
        )

    def scenario(self, raw: dict) -> Scenario:
        allowed = {
            "name",
            "description",
            "world",
            "robots",
            "time_limit_s",
            "dt_s",
            "lps_m",
            "lps_source",
            "limits",
            "sensors",
            "events",
            "pedestrians",
            "recorded_crowd",
        }
        self.mapping(raw, "", allowed, {"name", "description", "world", "robots"})
        robots = raw["robots"]
        if not isinstance(robots, list) or not robots:
            raise self.err("robots", "expected a non-empty list of robots")
        if len(robots) > 16:
            raise self.err("robots", f"at most 16 robots, got {len(robots)}")
        sensors = self.mapping(raw.get("sensors", {}), "sensors", {"lidar", "depth"})
        limits = self.simple(LimitsSpec, raw.get("limits", {}), "limits")
        if limits.v_min > limits.v_max:
            raise self.err(
                "limits",
                f"range limits out of order: v_min {limits.v_min:g} > v_max {limits.v_max:g}",
            )
        lidar = self.simple(LidarSpec, sensors.get("lidar", {}), "sensors.lidar")
        depth = self.simple(DepthSpec, sensors.get("depth", {}), "sensors.depth")
        if depth.min_range_m >= depth.max_range_m:
            raise self.err("sensors.depth", "range limits out of order: min_range_m >= max_range_m")
        if lidar.fov_deg <= 0 or lidar.fov_deg > 360 or lidar.max_range_m <= 0:
            raise self.err("sensors.lidar", "fov_deg must be in (0, 360] and max_range_m > 0")
        peds = raw.get("pedestrians", [])
        if not isinstance(peds, list):
            raise self.err("pedestrians", "expected a list of pedestrian groups")
        rec = raw.get("recorded_crowd")
        scenario = Scenario(
            name=self.string(raw["name"], "name"),
            description=self.string(raw["description"], "description"),
            world=self.world(raw["world"]),
            robots=tuple(self.robot(r, f"robots[{i}]") for i, r in enumerate(robots)),
            source=self.src,
            time_limit_s=self.number(
                raw.get("time_limit_s", 60.0), "time_limit_s", 0.0, 3600.0, strict_lo=True
            ),
            dt_s=self.number(raw.get("dt_s", 0.1), "dt_s", 0.0, 1.0, strict_lo=True),
            lps_m=(
                None
                if raw.get("lps_m") is None
                else self.number(raw["lps_m"], "lps_m", 0.0, 100.0, strict_lo=True)
            ),
            lps_source=self.string(
                raw.get("lps_source", "static"), "lps_source", ("static", "crowd")
            ),
            limits=limits,
            sensors=SensorsSpec(lidar, depth),
            events=self.simple(EventsSpec, raw.get("events", {}), "events"),
            pedestrians=tuple(self.ped_group(g, f"pedestrians[{i}]") for i, g in enumerate(peds)),
            recorded_crowd=None if rec is None else self.recorded(rec, "recorded_crowd"),
        )
        return scenario


def _package_path(folder: str) -> Path:
    return sdf_dir() if folder == "sdf" else data_dir()


def replace_recorded_file(scenario: Scenario, file: str | Path) -> Scenario:
    """The scenario with its recorded crowd read from ``file`` instead (``--trajectories``)."""
    from dataclasses import replace

    if scenario.recorded_crowd is None:
        raise ScenarioError(
            scenario.source,
            "recorded_crowd",
            "--trajectories needs a scenario with a recorded crowd (e.g. replay)",
        )
    from crowdsteer.world.trajectories import RecordedCrowdData, busiest_cell

    p = Path(file)
    if not p.is_file():
        raise ScenarioError(str(p), "recorded_crowd.file", "trajectory file not found")
    rc = scenario.recorded_crowd
    # The scenario's start and goal sit on opposite sides of the origin: put the new file's
    # busiest 2 m cell there, and draw time offsets inside its recording.
    data = RecordedCrowdData.load(p, rc.frame_period_s)
    centre = busiest_cell(data.all_points())
    hi = max(0.0, data.duration_s - scenario.time_limit_s)
    times = Range(min(rc.time_offset_s.lo, hi), min(rc.time_offset_s.hi, hi))
    new = replace(rc, file=p.resolve(), offset=(float(-centre[0]), float(-centre[1])),
                  time_offset_s=times)  # fmt: skip
    return replace(scenario, recorded_crowd=new)


__all__ = [
    "Scenario",
    "ScenarioError",
    "Range",
    "Pose2",
    "RobotSpec",
    "PedestrianGroupSpec",
    "RecordedCrowdSpec",
    "load_scenario",
    "list_scenarios",
    "resolve_scenario",
]
