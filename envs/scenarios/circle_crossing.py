"""``circle_crossing``: CrowdNav's standard test set with this benchmark's radii.

Scene ``k`` uses ``np.random.RandomState(1000 + k)`` (CrowdNav's test seeds).
The robot starts at (0, -4) heading pi/2 at rest, goal (0, 4).  Five
pedestrians are placed one by one: angle ``= random() * 2 pi``, then noise
``(random() - 0.5) * v_pref`` on x and on y (v_pref = 1, so U(-0.5, 0.5)), on a
circle of radius 4; the goal is the antipode ``(-px, -py)``.  A position is
redrawn while it lies closer than ``r_h + r_agent + discomfort_dist`` (0.25 +
0.25 + 0.2 = 0.7 m here; CrowdNav's own radii 0.3 give 0.8 m) to the position
or the goal of the robot or of any pedestrian already placed.  Pedestrians
start at rest with preferred speed 1 m/s; no map.
"""

from __future__ import annotations

import math

import numpy as np

from envs.scenarios.common import check_index, resting_crowd_scene
from envs.types import DEFAULT_RADIUS, Scene

SUITE = "circle_crossing"
SIZE = 500
SEED_OFFSET = 1000
CIRCLE_RADIUS = 4.0
HUMAN_NUM = 5
V_PREF = 1.0
DISCOMFORT_DIST = 0.2
MAX_DRAWS = 100_000  # guard on the rejection loop (never reached)


def generate(index: int) -> Scene:
    """Scene ``index`` (0..499) of the circle-crossing set."""
    index = check_index(SUITE, index, SIZE)
    seed = SEED_OFFSET + index
    rng = np.random.RandomState(seed)
    radius = DEFAULT_RADIUS
    min_dist = radius + radius + DISCOMFORT_DIST
    robot = (0.0, -CIRCLE_RADIUS, 0.0, CIRCLE_RADIUS)  # px, py, gx, gy
    agents = [robot]
    for i in range(HUMAN_NUM):
        for _ in range(MAX_DRAWS):
            angle = rng.random_sample() * np.pi * 2
            nx = (rng.random_sample() - 0.5) * V_PREF
            ny = (rng.random_sample() - 0.5) * V_PREF
            px = CIRCLE_RADIUS * math.cos(angle) + nx
            py = CIRCLE_RADIUS * math.sin(angle) + ny
            if all(math.hypot(px - a[0], py - a[1]) >= min_dist and math.hypot(px - a[2], py - a[3]) >= min_dist
                   for a in agents):
                break
        else:  # pragma: no cover - guard only
            raise RuntimeError(f"circle_crossing seed {seed}: pedestrian {i} could not be placed")
        agents.append((px, py, -px, -py))
    peds = np.array(agents[1:])
    return resting_crowd_scene(
        robot_start=(0.0, -CIRCLE_RADIUS, np.pi / 2), goal=(0.0, CIRCLE_RADIUS), ped_positions=peds[:, :2],
        ped_goals=peds[:, 2:], pref_speed=V_PREF, radius=radius, category="circle_crossing", suite=SUITE,
        index=index, seed=seed)
