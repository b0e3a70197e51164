"""Escape fallback after a rejected projection (planners/sogudiff/projection/escape.py): known values and cases."""

import math

import numpy as np
import pytest

from planners.sogudiff.projection.escape import (ESCAPE_MARGIN, choose_escape, escape_references, fan_headings,
                                      min_separation, stop_rollout)
from planners.sogudiff.projection.ocp import FeasibilityProjection, ProjectionConfig

NO_CELLS = np.zeros((0, 2))


@pytest.fixture(scope="module")
def projection():
    return FeasibilityProjection()


def straight_reference(length: float = 1.5) -> np.ndarray:
    return np.column_stack([np.linspace(0.0, length, 32), np.zeros(32)])


def test_fan_headings_known_values():
    np.testing.assert_allclose(np.degrees(fan_headings(4)), [0, 90, -90, 180], atol=1e-9)
    np.testing.assert_allclose(np.degrees(fan_headings(8)), [0, 45, -45, 90, -90, 135, -135, 180], atol=1e-9)
    np.testing.assert_allclose(fan_headings(1), [0.0])
    for bad in (0, -2, 2.5, True):
        with pytest.raises(ValueError, match="fan_headings"):
            fan_headings(bad)


def test_escape_references_accelerate_along_each_heading():
    refs = escape_references(0.5, [0.0, math.pi / 2])
    assert refs.shape == (2, 32, 2)
    np.testing.assert_allclose(refs[:, 0], 0.0)
    # v0 = 0.5 reaches v_max = 1 after 1/3 s (0.25 m), then 1 m/s for the remaining 1.2167 s
    np.testing.assert_allclose(refs[0, -1], [0.25 + (1.55 - 1 / 3), 0.0], atol=1e-12)
    np.testing.assert_allclose(refs[1, -1], [0.0, 0.25 + (1.55 - 1 / 3)], atol=1e-12)
    np.testing.assert_allclose(refs[0, 2], [0.5 * 0.1 + 0.75 * 0.01, 0.0], atol=1e-12)  # s = v0 t + a t^2 / 2
    with pytest.raises(ValueError, match="v0"):
        escape_references(float("nan"), [0.0])


def test_stop_rollout_brakes_to_standstill():
    X = stop_rollout(0.75, 1.0)
    assert X.shape == (32, 5)
    # 0.75 m/s at 1.5 m/s^2: standstill after 0.5 s, 0.1875 m travelled (along a curve: omega decays too)
    np.testing.assert_allclose(X[10:, 3], 0.0, atol=1e-12)
    np.testing.assert_allclose(X[-1, 4], 0.0, atol=1e-12)
    assert math.hypot(*X[-1, :2]) == pytest.approx(0.1875, abs=0.01)
    np.testing.assert_allclose(stop_rollout(0.0, 0.0)[:, :2], 0.0)


def test_min_separation_known_values():
    standing = stop_rollout(0.0, 0.0)
    # a pedestrian 2 m ahead walking at the robot at 1 m/s: closest at t = 1.55 s, 0.45 m
    peds = np.array([[2.0, 0.0, -1.0, 0.0]])
    assert min_separation(standing, peds, NO_CELLS) == pytest.approx(0.45)
    assert min_separation(standing, peds[:, :4] * [1, 1, 0, 0], NO_CELLS) == pytest.approx(2.0)
    assert min_separation(standing, np.zeros((0, 4)), np.array([[0.0, -0.9]])) == pytest.approx(0.9)
    assert min_separation(standing, np.zeros((0, 4)), NO_CELLS) == math.inf
    with pytest.raises(ValueError, match="states"):
        min_separation(standing[:10], peds, NO_CELLS)


def test_no_escape_where_standing_keeps_the_clearance(projection):
    peds = np.array([[0.8, 0.0, 0.0, 0.0]])  # standing still, 0.8 m ahead: stopping keeps 0.8 > 0.65 m
    rejected = projection.solve(straight_reference(3.0), 0.0, 0.0, peds, NO_CELLS)
    assert choose_escape(projection, rejected, 0.0, 0.0, peds, NO_CELLS, 8) is None
    strict = FeasibilityProjection(ProjectionConfig(max_deviation=0.01))  # rejected by deviation, no obstacle
    rejected = strict.solve(straight_reference(3.0), 0.0, 0.0, np.zeros((0, 4)), NO_CELLS)
    assert not rejected.accepted
    assert choose_escape(strict, rejected, 0.0, 0.0, np.zeros((0, 4)), NO_CELLS, 8) is None


def test_accepted_escape_from_an_approaching_pedestrian(projection):
    """A pedestrian 1 m ahead walking at the robot at 0.3 m/s: the straight reference is rejected, standing
    comes within the clearance (0.535 m), an escape heading is accepted and keeps more than the clearance."""
    peds = np.array([[1.0, 0.0, -0.3, 0.0]])
    rejected = projection.solve(straight_reference(), 0.0, 0.0, peds, NO_CELLS)
    assert not rejected.accepted and rejected.reason == "penetration"
    stop_sep = min_separation(stop_rollout(0.0, 0.0), peds, NO_CELLS)
    assert stop_sep == pytest.approx(1.0 - 0.3 * 1.55)
    esc = choose_escape(projection, rejected, 0.0, 0.0, peds, NO_CELLS, 8)
    assert esc is not None and esc.accepted and esc.reason == "ok"
    assert min_separation(esc.states, peds, NO_CELLS) >= projection.config.clearance
    with_four = choose_escape(projection, rejected, 0.0, 0.0, peds, NO_CELLS, 4)
    assert with_four is not None and with_four.accepted


def test_least_bad_escape_when_nothing_is_accepted(projection):
    """Head-on at 1 m/s from 1.2 m: no plan keeps the clearance, standing is run over (separation 0);
    the escape followed (marked accepted, reason "escape") keeps at least the margin more."""
    peds = np.array([[1.2, 0.0, -1.0, 0.0]])
    rejected = projection.solve(straight_reference(), 0.0, 0.0, peds, NO_CELLS)
    assert not rejected.accepted
    esc = choose_escape(projection, rejected, 0.0, 0.0, peds, NO_CELLS, 8)
    assert esc is not None and esc.accepted and esc.reason == "escape"
    stop_sep = min_separation(stop_rollout(0.0, 0.0), peds, NO_CELLS)
    assert stop_sep == pytest.approx(0.0, abs=1e-9)
    assert min_separation(esc.states, peds, NO_CELLS) >= stop_sep + ESCAPE_MARGIN
    assert esc.max_penetration > projection.config.max_penetration  # not what the acceptance rule would pass
