"""``training_encounters``: head-on and overtaking encounters whose passing side is open.

A supplement to the :mod:`~envs.scenarios.training` stream for the *pass* style axis
(a deviation from the paper's recipe, which draws every demonstration from the
``training`` stream).  Measured on that stream (expert with pass = +1 vs -1, best
mode, passing side at the closest approach to the nearest oncoming pedestrian):
in 56 ``oncoming`` / ``overtake`` scenes whose goal lies within 45 deg of the
robot's heading, the expert's plan changed side in 3; on the 22 head-on scenes of
``geometric_100`` it changed side in 21.  The training scenes start the robot with
a turn rate ``U(-pi, pi)`` and put the encounter wherever the goal is, so within
the 1.55 s plan the side is usually fixed by the dynamics and the pass cost is paid,
not avoided; a model trained on them has almost nothing to learn the pass axis
from.  This stream draws encounters where either side is reachable.

Scene ``k`` is a pure function of ``k`` (seed ``3_000_000 + k``).  Draw order of one
attempt (``np.random.default_rng([seed, attempt])``):

1. goal at distance U(3.5, 7) and bearing U(-30, 30) deg, clipped to +-7.5 m;
2. a procedural map (the ``training`` types) with probability 0.4;
3. robot state: v0 as in ``training`` (0 w.p. 0.15, 1 w.p. 0.10, else U(0, 1)),
   ``w0 ~ N(0, 0.3)`` clipped to +-1 rad/s;
4. encounter: ``head_on`` (0.7) - 1 to 3 pedestrians walking against the goal
   direction, the first U(2.5, 6) m along the goal line (at most the goal distance
   + 1 m), the next ones U(1.5, 2.2) m further, lateral N(0, 0.3) m, speed U(0.4,
   1.4) m/s, aim jitter N(0, 4 deg); or ``overtake`` (0.3) - 1 or 2 slower walkers
   (speed U(0, 0.6) m/s, along the goal direction) U(1.8, 4) m ahead, lateral
   N(0, 0.3) m, the second 1.5 m further;
5. 0-4 filler pedestrians in uniform directions (the ``training`` spot sampler);
6. the ``training`` spawn rules, sanitising, 10-pedestrian cap and reachability
   filter; an attempt where no encounter pedestrian could be placed, or whose goal
   is unreachable, is rejected; a rejected attempt is redrawn with ``[seed, attempt + 1]`` (at most 20,
   then the last attempt without pedestrians, meta ``fallback=True``).

Scene tags: ``category`` is ``head_on`` or ``overtake``; ``meta`` holds
``map_type``, ``attempt``, ``fallback`` and ``has_map``.
"""

from __future__ import annotations

import math

import numpy as np

from envs.scenarios import maps
from envs.scenarios import training as T
from envs.scenarios.common import check_index
from envs.types import Scene

SUITE = "training_encounters"
SEED_OFFSET = 3_000_000
GOAL_DISTANCE = (3.5, 7.0)
GOAL_BEARING = math.radians(30.0)
MAP_PRESENCE = 0.4
W0_STD, W0_MAX = 0.3, 1.0
HEAD_ON_PROB = 0.7
FIRST_ALONG = (2.5, 6.0)
NEXT_GAP = (1.5, 2.2)
LATERAL_STD = 0.3
HEAD_ON_SPEED = (0.4, 1.4)
AIM_STD = math.radians(4.0)
OVERTAKE_SPEED = (0.0, 0.6)
OVERTAKE_ALONG = (1.8, 4.0)
OVERTAKE_GAP = 1.5
FILLERS = (0, 4)


def _walker(pl: "T.Placement", along: float, lateral: float, speed: float, toward: bool):
    """A pedestrian ``along`` m down the goal line, ``lateral`` m to its left, walking against (``toward``)
    or with the goal direction; ``None`` when it breaks a spawn rule."""
    d, p = pl.d, pl.perp
    x, y = along * d[0] + lateral * p[0], along * d[1] + lateral * p[1]
    sign = -1.0 if toward else 1.0
    ux, uy = T.rotate(sign * d[0], sign * d[1], pl.rng.normal(0.0, AIM_STD))
    state = [x, y, ux * speed, uy * speed]
    return state if pl.admissible(*state) else None


def _head_on(pl: "T.Placement") -> int:
    """Place the oncoming walkers; returns how many were placed."""
    rng = pl.rng
    along = rng.uniform(FIRST_ALONG[0], min(FIRST_ALONG[1], pl.length + 1.0))
    placed = 0
    for k in range(int(rng.integers(1, 4))):
        if k:
            along += rng.uniform(*NEXT_GAP)
        for _ in range(T.MAX_PLACEMENT_ATTEMPTS):
            s = _walker(pl, along, rng.normal(0.0, LATERAL_STD), rng.uniform(*HEAD_ON_SPEED), toward=True)
            if s is not None:
                pl.add(s)
                placed += 1
                break
    return placed


def _overtake(pl: "T.Placement") -> int:
    """Place the slower walkers ahead; returns how many were placed."""
    rng = pl.rng
    along = rng.uniform(*OVERTAKE_ALONG)
    speed = rng.uniform(*OVERTAKE_SPEED)
    placed = 0
    for k in range(int(rng.integers(1, 3))):
        for _ in range(T.MAX_PLACEMENT_ATTEMPTS):
            s = _walker(pl, along + k * OVERTAKE_GAP, rng.normal(0.0, LATERAL_STD), speed, toward=False)
            if s is not None:
                pl.add(s)
                placed += 1
                break
    return placed


def ahead_start(rng: np.random.Generator, goal_distance=GOAL_DISTANCE, goal_bearing=GOAL_BEARING,
                map_presence=MAP_PRESENCE, w0_std=W0_STD, w0_max=W0_MAX) -> dict:
    """Steps 1-3 of an encounter draw: a goal ahead, an optional procedural map, the robot's (v0, w0),
    and the empty :class:`training.Placement` (key ``pl``)."""
    dist = rng.uniform(*goal_distance)
    bearing = rng.uniform(-goal_bearing, goal_bearing)
    goal = np.clip(np.array([dist * math.cos(bearing), dist * math.sin(bearing)]), -T.POSITION_BOUND,
                   T.POSITION_BOUND)
    grid, map_type = maps.sample_procedural_map(goal, rng) if rng.random() < map_presence else (None, "none")
    v0 = T.initial_speed(rng)
    w0 = float(np.clip(rng.normal(0.0, w0_std), -w0_max, w0_max))
    return dict(goal=goal, grid=grid, map_type=map_type, v0=float(v0), w0=w0, pl=T.Placement(rng, grid, goal))


def finish_draw(pl: "T.Placement", fillers: tuple[int, int]) -> tuple[np.ndarray, np.ndarray]:
    """Steps 5-6 of an encounter draw: filler pedestrians, the ``training`` sanitising and the
    10-pedestrian cap; returns (states [N, 4], group ids [N])."""
    rng = pl.rng
    for _ in range(int(rng.integers(fillers[0], fillers[1] + 1))):
        spot = pl.random_spot()
        if spot is not None:
            pl.add(pl.make_pedestrian(*spot, toward_robot_prob=0.0, static=False))
    T.sanitise(pl)
    states = np.array(pl.peds, dtype=np.float64).reshape(-1, 4)
    groups = np.array(pl.groups, dtype=np.int64).reshape(-1)
    if len(states) > T.MAX_PEDESTRIANS:
        order = np.argsort(np.hypot(states[:, 0], states[:, 1]), kind="stable")[:T.MAX_PEDESTRIANS]
        states, groups = states[order], groups[order]
    return states, T.clean_groups(groups)


def _attempt(rng: np.random.Generator) -> dict:
    start = ahead_start(rng)
    pl = start.pop("pl")
    category = "head_on" if rng.random() < HEAD_ON_PROB else "overtake"
    encounter = (_head_on if category == "head_on" else _overtake)(pl)
    states, groups = finish_draw(pl, FILLERS)
    return dict(category=category, states=states, groups=groups, encounter=encounter, **start)


def encounter_scene(suite: str, index: int, seed: int, attempt_fn) -> Scene:
    """The scene of an encounter stream: ``attempt_fn(rng)`` redrawn with ``[seed, attempt]`` until its
    encounter is placed and the goal is reachable (at most 20 attempts, then the last one without
    pedestrians, meta ``fallback=True``)."""
    draw, attempt, fallback = None, 0, False
    for attempt in range(T.MAX_SCENE_ATTEMPTS):
        draw = attempt_fn(np.random.default_rng([seed, attempt]))
        if draw["encounter"] and T.draw_reachable(draw):
            break
    else:
        fallback = True
        draw["states"] = np.zeros((0, 4))
        draw["groups"] = np.zeros(0, dtype=np.int64)
    meta = {"map_type": draw["map_type"], "attempt": attempt, "fallback": fallback}
    return T.scene_from_draw(draw, suite, index, seed, attempt, meta)


def generate(index: int) -> Scene:
    """Scene ``index`` (>= 0) of the encounter stream."""
    index = check_index(SUITE, index, None)
    return encounter_scene(SUITE, index, SEED_OFFSET + index, _attempt)
