"""The typed form of a scenario file: frozen dataclasses with units in their field names, and
the error every invalid file raises. ``crowdsteer.world.scenario`` loads and validates files
into them.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from crowdsteer.errors import InputError


class ScenarioError(InputError):
    """A scenario that cannot be used. ``str()`` is '<file>: <field>: <reason>' (without the
    field where the whole file is at fault)."""

    def __init__(self, source: str, field_path: str, reason: str):
        self.source, self.field_path, self.reason = source, field_path, reason
        super().__init__(
            f"{source}: {field_path}: {reason}" if field_path else f"{source}: {reason}"
        )

    def __reduce__(self):
        # Raised in an evaluation worker, it must unpickle in the parent: the default
        # reduction would call __init__ with the one message argument, which kills the pool's
        # result thread and leaves the run waiting forever.
        return type(self), (self.source, self.field_path, self.reason)


@dataclass(frozen=True)
class Range:
    """A uniform range [lo, hi]; lo == hi is a fixed value."""

    lo: float
    hi: float

    @property
    def mid(self) -> float:
        return 0.5 * (self.lo + self.hi)


@dataclass(frozen=True)
class Pose2:
    x: Range
    y: Range
    yaw: Range = Range(0.0, 0.0)


@dataclass(frozen=True)
class RobotSpec:
    profile: str
    start: Pose2
    goal: Pose2
    waypoints: tuple[tuple[float, float], ...] = ()
    face_goal: bool = False  # start yaw points at the goal (yaw range is added)


@dataclass(frozen=True)
class LimitsSpec:
    v_min: float = 0.0
    v_max: float = 1.0
    w_max: float = 0.4


@dataclass(frozen=True)
class LidarSpec:
    enabled: bool = True
    num_beams: int = 512
    fov_deg: float = 240.0
    max_range_m: float = 4.0
    noise_std_m: float = 0.0


@dataclass(frozen=True)
class DepthSpec:
    enabled: bool = True
    width: int = 150
    height: int = 120
    fov_y_deg: float = 49.5
    min_range_m: float = 1.4
    max_range_m: float = 5.0
    noise_std_m: float = 0.2  # the paper's N(0, 0.2) on every depth pixel (m)


@dataclass(frozen=True)
class SensorsSpec:
    lidar: LidarSpec = LidarSpec()
    depth: DepthSpec = DepthSpec()


@dataclass(frozen=True)
class EventsSpec:
    goal_tolerance_m: float = 0.3
    waypoint_tolerance_m: float = 0.5
    collision_clearance_m: float = 0.0


@dataclass(frozen=True)
class PedestrianGroupSpec:
    """A group of simulated pedestrians with one behaviour."""

    count: int
    spawn_x: Range
    spawn_y: Range
    behaviour: str = "walk"  # walk | stand
    route: tuple[tuple[float, float], ...] = ()
    route_jitter_m: float = 0.0
    speed_mean: float = 1.3
    speed_std: float = 0.15
    robot_aware: bool = False
    pairs: int = 0  # how many of ``count`` walk as side-by-side pairs (2 people each)
    end: str = "stop"  # stop | loop
    start_time_s: Range = Range(0.0, 0.0)
    layout: str = "random"  # random: anywhere in the spawn box; row: evenly across spawn.y
    # Least centre distance (m) between this group's random spawns (0.6 m to everyone else):
    # people walking in a file keep more than the social force's reach apart, or they shove
    # each other out of it.
    spawn_spacing_m: float = 0.6
    # first: every walker walks the whole route; ahead: it joins the route at the first point
    # nearer the route's end than its spawn (walkers spread along a lane keep to the lane
    # without turning back to its first points).
    route_start: str = "first"


@dataclass(frozen=True)
class RecordedCrowdSpec:
    file: Path
    frame_period_s: float = 0.4
    offset: tuple[float, float] = (0.0, 0.0)
    yaw_deg: float = 0.0
    time_offset_s: Range = Range(0.0, 0.0)


@dataclass(frozen=True)
class Scenario:
    name: str
    description: str
    world: Path
    robots: tuple[RobotSpec, ...]
    source: str = "<memory>"
    time_limit_s: float = 60.0
    dt_s: float = 0.1
    lps_m: float | None = None
    lps_source: str = "static"  # static | crowd
    limits: LimitsSpec = LimitsSpec()
    sensors: SensorsSpec = SensorsSpec()
    events: EventsSpec = EventsSpec()
    pedestrians: tuple[PedestrianGroupSpec, ...] = ()
    recorded_crowd: RecordedCrowdSpec | None = None

    @property
    def num_pedestrians(self) -> int:
        return sum(g.count for g in self.pedestrians)
