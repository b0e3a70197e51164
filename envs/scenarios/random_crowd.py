"""``random_crowd``: the paper's 500-scene comparison set.

Scene ``k`` reproduces the paper environment's "evaluation" episode with seed
``1010 + k`` (``np.random.RandomState``; the paper's seeds 1010 ... 1509) and
its draw order:

1. ``human_num = randint(1, 11)`` (1-10 pedestrians);
2. robot start ``(px, py) ~ U(-7.5, 7.5)^2`` (x first, then y);
3. robot goal ``~ U(-7.5, 7.5)^2``, redrawn until it is more than 5 m from the start;
4. heading ``~ U(-pi, pi)``; the robot starts at rest;
5. the pedestrians one by one, each start then its goal:
   the start ``~ U(-7.5, 7.5)^2`` is redrawn while it lies closer than
   ``2 (r_h + r_a) + discomfort = 1.2 m`` to the robot's position or to any
   pedestrian already placed; the goal ``~ U(-7.5, 7.5)^2`` is redrawn while it
   lies closer than 1.2 m to the robot's goal or to any earlier pedestrian's goal.

Pedestrians start at rest with preferred speed 1 m/s, radius 0.25 m; no map.
"""

from __future__ import annotations

import math

import numpy as np

from envs.scenarios.common import check_index, resting_crowd_scene
from envs.types import DEFAULT_RADIUS, Scene

SUITE = "random_crowd"
SIZE = 500
SEED_OFFSET = 1010
HALF_WIDTH = 7.5  # square_width / 2
MIN_GOAL_DISTANCE = 5.0
DISCOMFORT_DIST = 0.2
PREF_SPEED = 1.0
#: Bound on every rejection loop (never reached by the 500 scenes; a guard only).
MAX_DRAWS = 100_000


def _separation(radius: float) -> float:
    """The paper environment's spawn separation ``2 (r_h + r_agent) + discomfort_dist``."""
    return 2 * (radius + radius) + DISCOMFORT_DIST


def _draw_away(rng: np.random.RandomState, others: list[tuple[float, float]], min_dist: float,
               what: str, seed: int) -> tuple[float, float]:
    for _ in range(MAX_DRAWS):
        x = rng.uniform(-HALF_WIDTH, HALF_WIDTH)
        y = rng.uniform(-HALF_WIDTH, HALF_WIDTH)
        if all(math.hypot(x - ox, y - oy) >= min_dist for ox, oy in others):
            return x, y
    raise RuntimeError(f"random_crowd seed {seed}: no admissible {what} after {MAX_DRAWS} draws")


def generate(index: int) -> Scene:
    """Scene ``index`` (0..499) of the random-crowd comparison set."""
    index = check_index(SUITE, index, SIZE)
    return scene_from_seed(SEED_OFFSET + index, index=index)


def scene_from_seed(seed: int, index: int = -1, suite: str = SUITE) -> Scene:
    """A scene of the random-crowd distribution drawn with ``seed`` (the draw order of the module
    docstring).  The comparison set is seeds 1010-1509; the learned baselines train and validate on
    seeds outside that range (:mod:`baselines.value_rl.train`)."""
    rng = np.random.RandomState(int(seed))
    radius = DEFAULT_RADIUS
    sep = _separation(radius)

    human_num = int(rng.randint(1, 11))
    px = rng.uniform(-HALF_WIDTH, HALF_WIDTH)
    py = rng.uniform(-HALF_WIDTH, HALF_WIDTH)
    for _ in range(MAX_DRAWS):
        gx = rng.uniform(-HALF_WIDTH, HALF_WIDTH)
        gy = rng.uniform(-HALF_WIDTH, HALF_WIDTH)
        if math.sqrt((gx - px) ** 2 + (gy - py) ** 2) > MIN_GOAL_DISTANCE:
            break
    else:  # pragma: no cover - guard only
        raise RuntimeError(f"random_crowd seed {seed}: no goal > {MIN_GOAL_DISTANCE} m away")
    heading = rng.uniform(-np.pi, np.pi)

    starts: list[tuple[float, float]] = [(px, py)]
    goals: list[tuple[float, float]] = [(gx, gy)]
    for i in range(human_num):
        starts.append(_draw_away(rng, starts, sep, f"start of pedestrian {i}", seed))
        goals.append(_draw_away(rng, goals, sep, f"goal of pedestrian {i}", seed))

    return resting_crowd_scene(
        robot_start=(px, py, heading), goal=(gx, gy), ped_positions=np.array(starts[1:]),
        ped_goals=np.array(goals[1:]), pref_speed=PREF_SPEED, radius=radius, category="random", suite=suite,
        index=index, seed=seed, meta={"human_num": human_num})
