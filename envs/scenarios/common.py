"""Helpers shared by the scenario suites.

:func:`pedestrians_from_states` turns constant-velocity pedestrian states
``[x, y, vx, vy]`` into the Scene's pedestrian arrays the way the paper's
environment builds humans from a stored ("npz hard") scene:
preferred speed ``max(speed, 0.2)``; goal ``pos + vel * (time_limit + U(5, 10))``
when the speed exceeds 0.05 m/s, otherwise the pedestrian's own position (it
stands), in which case its velocity is set to exactly zero.
"""

from __future__ import annotations

import numpy as np

from envs.types import DEFAULT_RADIUS, Scene

#: Episode time limit of the paper's environment; used for the goal propagation.
TIME_LIMIT = 25.0
#: Below this speed a stored pedestrian stands.
STANDING_SPEED = 0.05
#: Floor of the preferred speed of a stored pedestrian.
MIN_PREF_SPEED = 0.2


def pedestrians_from_states(states, rng: np.random.Generator | np.random.RandomState,
                            radius: float = DEFAULT_RADIUS) -> dict:
    """Scene keyword arrays for pedestrians given as rows ``[x, y, vx, vy]``.

    One ``U(5, 10)`` is drawn from ``rng`` per pedestrian, in row order, whether
    or not it moves, so the stream does not depend on which pedestrians stand.
    """
    arr = np.asarray(states, dtype=np.float64).reshape(-1, 4)
    n = arr.shape[0]
    pos = arr[:, :2].copy()
    vel = arr[:, 2:].copy()
    extra = rng.uniform(5.0, 10.0, size=n) if n else np.zeros(0)
    speed = np.hypot(vel[:, 0], vel[:, 1])
    moving = speed > STANDING_SPEED
    goals = pos.copy()
    goals[moving] = pos[moving] + vel[moving] * (TIME_LIMIT + extra[moving])[:, None]
    vel[~moving] = 0.0
    return dict(
        ped_positions=pos,
        ped_velocities=vel,
        ped_goals=goals,
        ped_pref_speeds=np.maximum(speed, MIN_PREF_SPEED),
        ped_radii=np.full(n, float(radius)),
    )


def check_index(suite: str, index, size: int | None) -> int:
    """Validate a scene index: an int (not bool) in ``[0, size)`` (``size=None``: any index >= 0)."""
    if isinstance(index, (bool, np.bool_)) or not isinstance(index, (int, np.integer)):
        raise ValueError(f"scene index for suite {suite!r} must be an integer, got {index!r}")
    index = int(index)
    if size is None:
        if index < 0:
            raise ValueError(f"scene index {index} for suite {suite!r} is invalid; allowed: index >= 0")
    elif not 0 <= index < size:
        raise ValueError(f"scene index {index} is outside suite {suite!r}; valid range: 0..{size - 1}")
    return index


def categorical(rng: np.random.Generator, table: dict[str, float]) -> str:
    """One key of ``table`` drawn with probability proportional to its value (one ``rng.random()``)."""
    total = float(sum(table.values()))
    u = rng.random() * total
    acc = 0.0
    last = None
    for name, p in table.items():
        acc += p
        last = name
        if u < acc:
            return name
    return last


def resting_crowd_scene(robot_start, goal, ped_positions, ped_goals, pref_speed: float, radius: float,
                        category: str, suite: str, index: int, seed: int, meta: dict | None = None) -> Scene:
    """A CrowdNav-style open scene: robot at rest, pedestrians at rest with their own goals, no groups, no map."""
    ped_positions = np.asarray(ped_positions, dtype=np.float64).reshape(-1, 2)
    n = ped_positions.shape[0]
    return Scene(
        robot_start=np.asarray(robot_start, dtype=np.float64), goal=np.asarray(goal, dtype=np.float64),
        ped_positions=ped_positions, ped_velocities=np.zeros((n, 2)),
        ped_goals=np.asarray(ped_goals, dtype=np.float64).reshape(-1, 2), ped_pref_speeds=np.full(n, pref_speed),
        ped_radii=np.full(n, radius), ped_group_ids=np.full(n, -1, dtype=np.int64), robot_speed=0.0,
        robot_omega=0.0, robot_radius=radius, occupancy=None, category=category, suite=suite, index=index,
        seed=seed, meta=dict(meta or {}))
