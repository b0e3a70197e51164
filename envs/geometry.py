"""Small geometric helpers shared by the simulator, the planners and the metrics."""

from __future__ import annotations

import numpy as np


def wrap_angle(angle):
    """Wrap an angle (scalar or array) to [-pi, pi)."""
    return (np.asarray(angle) + np.pi) % (2.0 * np.pi) - np.pi


def segment_point_distance(a: np.ndarray, b: np.ndarray, points: np.ndarray) -> np.ndarray:
    """Distance from each of ``points [M, 2]`` to the segment a-b (a, b of shape (2,))."""
    ab = b - a
    denom = float(ab @ ab)
    rel = points - a
    if denom <= 1e-18:
        return np.linalg.norm(rel, axis=-1)
    s = np.clip(rel @ ab / denom, 0.0, 1.0)
    return np.linalg.norm(rel - s[:, None] * ab, axis=-1)


def swept_min_distance(robot_start, robot_end, ped_start, ped_end) -> np.ndarray:
    """Minimum centre distance between the robot and each pedestrian over one step.

    Both move on straight lines at constant speed over the step, so the relative
    position is ``r(s) = r0 + s * (r1 - r0)`` for s in [0, 1], with
    ``r0 = robot_start - ped_start`` and ``r1 = robot_end - ped_end``; the
    minimum of ``|r(s)|`` is the distance from the origin to that segment.  This is
    CrowdNav's continuous collision test written with the
    actual displacements of both agents.

    Arrays: robot_* (2,), ped_* (N, 2); returns (N,).
    """
    r0 = np.asarray(robot_start)[None, :] - np.asarray(ped_start)
    r1 = np.asarray(robot_end)[None, :] - np.asarray(ped_end)
    dr = r1 - r0
    denom = np.einsum("ij,ij->i", dr, dr)
    s = np.where(denom > 1e-18, -np.einsum("ij,ij->i", r0, dr) / np.maximum(denom, 1e-18), 0.0)
    s = np.clip(s, 0.0, 1.0)
    closest = r0 + s[:, None] * dr
    return np.linalg.norm(closest, axis=1)


def rotation(theta: float) -> np.ndarray:
    """2-D rotation matrix by ``theta``."""
    c, s = np.cos(theta), np.sin(theta)
    return np.array([[c, -s], [s, c]])
