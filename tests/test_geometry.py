"""Ray casting and distances against hand-computed values."""

import numpy as np
import pytest

from crowdsteer.world.geometry import (
    beam_directions,
    distance_to_circles,
    distance_to_rectangles,
    raycast_circles,
    raycast_rectangles,
    wrap_angle,
)


def test_beams_span_fov_right_to_left():
    d = beam_directions(0.0, np.deg2rad(240), 5)
    angles = np.rad2deg(np.arctan2(d[:, 1], d[:, 0]))
    np.testing.assert_allclose(angles, [-120, -60, 0, 60, 120], atol=1e-9)


def test_rectangle_hit_miss_and_inside():
    rects = np.array([[3.0, 0.0, 0.0, 0.1, 2.0]])  # face at x = 2.9
    dirs = np.array([[1.0, 0.0], [0.0, 1.0], [np.cos(0.5), np.sin(0.5)]])
    r = raycast_rectangles(np.zeros(2), dirs, rects, 4.0)
    assert r[0] == pytest.approx(2.9)
    assert r[1] == 4.0  # parallel to the face, misses
    assert r[2] == pytest.approx(2.9 / np.cos(0.5))
    inside = raycast_rectangles(np.array([3.0, 0.0]), dirs, rects, 4.0)
    np.testing.assert_allclose(inside, 0.0)


def test_rotated_rectangle():
    # A 45-degree rotated square of half size 0.5 at (2, 0): nearest corner at x = 2 - 0.707.
    rects = np.array([[2.0, 0.0, np.pi / 4, 0.5, 0.5]])
    r = raycast_rectangles(np.zeros(2), np.array([[1.0, 0.0]]), rects, 4.0)
    assert r[0] == pytest.approx(2.0 - np.sqrt(0.5))


def test_circle_hit_tangent_behind():
    circles = np.array([[0.0, 2.0, 0.5]])
    dirs = np.array([[0.0, 1.0], [0.0, -1.0], [1.0, 0.0]])
    r = raycast_circles(np.zeros(2), dirs, circles, 4.0)
    assert r[0] == pytest.approx(1.5)
    assert r[1] == 4.0  # behind the sensor
    assert r[2] == 4.0
    # Off-centre: origin (0.3, 0) straight up hits at y = 2 - sqrt(0.25 - 0.09).
    r2 = raycast_circles(np.array([0.3, 0.0]), dirs[:1], circles, 4.0)
    assert r2[0] == pytest.approx(2.0 - np.sqrt(0.16))


def test_no_shapes_and_never_nan():
    dirs = beam_directions(0.3, np.deg2rad(240), 64)
    assert np.all(raycast_rectangles(np.zeros(2), dirs, np.zeros((0, 5)), 4.0) == 4.0)
    assert np.all(raycast_circles(np.zeros(2), dirs, np.zeros((0, 3)), 4.0) == 4.0)


def test_signed_distances():
    rects = np.array([[0.0, 0.0, 0.0, 1.0, 0.5]])
    pts = np.array([[2.0, 0.0], [2.0, 1.5], [0.0, 0.0]])
    d = distance_to_rectangles(pts, rects)[:, 0]
    np.testing.assert_allclose(d, [1.0, np.sqrt(2.0), -0.5])
    c = distance_to_circles(pts, np.array([[2.0, 0.0, 0.5]]))[:, 0]
    np.testing.assert_allclose(c, [-0.5, 1.0, 1.5])


def test_wrap_angle():
    np.testing.assert_allclose(
        wrap_angle(np.array([3 * np.pi / 2, -3 * np.pi / 2])), [-np.pi / 2, np.pi / 2]
    )
