"""Shapes shared by the sensor tests."""

from pydrake.geometry import Box, Cylinder

WALL = (Box(0.2, 4.0, 2.0), (3.0, 0.0, 1.0))  # face at x = 2.9
POST = (Cylinder(0.5, 2.0), (0.0, 2.0, 1.0))  # circle r 0.5 at (0, 2)
