"""Robot profiles: footprint, limits and sensor mounts of the robots the paper used."""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class RobotProfile:
    """Physical description of a differential-drive robot.

    Body frame B: origin at the footprint centre on the ground, x forward, z up. Velocity limits
    are the hardware's; the policy's range is set per scenario (``RobotLimits``).
    """

    name: str
    sdf: str  # file under sdf/robots/
    footprint_radius_m: float  # radius of the circle that covers the footprint
    height_m: float
    hw_max_v_m_s: float
    max_accel_m_s2: float
    max_alpha_rad_s2: float
    lidar_xyz_m: tuple[float, float, float]  # lidar origin in B
    camera_xyz_m: tuple[float, float, float]  # depth camera origin in B, looking along +x_B


PROFILES: dict[str, RobotProfile] = {
    # Kobuki base: 0.354 m diameter, ~0.7 m/s top speed.
    "turtlebot2": RobotProfile(
        name="turtlebot2",
        sdf="turtlebot2.sdf",
        footprint_radius_m=0.177,
        height_m=0.48,
        hw_max_v_m_s=0.7,
        max_accel_m_s2=1.0,
        max_alpha_rad_s2=2.0,
        lidar_xyz_m=(0.05, 0.0, 0.30),
        camera_xyz_m=(0.11, 0.0, 0.45),
    ),
    # Jackal: 0.508 x 0.430 m body; the covering circle is conservative at the corners.
    "jackal": RobotProfile(
        name="jackal",
        sdf="jackal.sdf",
        footprint_radius_m=0.333,
        height_m=0.43,
        hw_max_v_m_s=2.0,
        max_accel_m_s2=2.0,
        max_alpha_rad_s2=4.0,
        lidar_xyz_m=(0.12, 0.0, 0.25),
        camera_xyz_m=(0.16, 0.0, 0.40),
    ),
}


@dataclass(frozen=True)
class RobotLimits:
    """Command limits (m/s, rad/s); the paper's policy range by default."""

    v_min: float = 0.0
    v_max: float = 1.0
    w_max: float = 0.4


def scenario_limits(scenario) -> RobotLimits:
    """The command limits of a scenario (its ``limits`` block), the one place they are read."""
    lim = scenario.limits
    return RobotLimits(lim.v_min, lim.v_max, lim.w_max)


def get_profile(name: str) -> RobotProfile:
    """The profile called ``name``; KeyError lists the known ones."""
    try:
        return PROFILES[name]
    except KeyError:
        raise KeyError(f"unknown robot profile '{name}'; known: {sorted(PROFILES)}") from None
