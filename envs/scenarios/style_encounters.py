"""``crossing_encounters`` and ``group_encounters``: where the yield and group labels decide the plan.

Supplements to the :mod:`~envs.scenarios.training` stream for the *yield* and *group*
style axes, built like :mod:`~envs.scenarios.encounters` is for the pass axis (a
deviation from the paper's recipe, which draws every demonstration from the
``training`` stream).  Measured with the sampling expert (best mode, one plan per
scene at the axis' -1 / 0 / +1, other axes 0; ``python -m bench.diagnostics.expert_axes``):
on the 173 crossing scenes (``side``, ``frontal``, ``pincer``, ``mixed``) among
``training`` scenes 200,000-200,999, yield +1 makes *more* forward progress in the
1.55 s plan than -1 (0.40 vs 0.32 m; the right way by > 0.1 m in 9 %), and on its 91
group scenes the gap to the group's member segment grows by 2 cm (1.02 -> 1.05 m;
> 0.1 m in 8 %): those scenes start the robot turning at up to pi rad/s toward a goal
in any direction, so the encounter rarely hinges on the label.  On ``geometric_100``
the same check gives 1.45 -> 1.39 m (15 %) and 1.59 -> 1.66 m (31 %).  These streams put a
crosser or a group in the way to a goal ahead: on their first 120 scenes, 1.24 ->
1.19 m (17 %) and 1.61 -> 1.81 m (51 %).

Scene ``k`` of each stream is a pure function of ``k`` (seeds ``4_000_000 + k`` and
``5_000_000 + k``).  Draw order of one attempt (``np.random.default_rng([seed, attempt])``):

1. goal at distance U(4, 7) and bearing U(-20, 20) deg;
2. a procedural map (the ``training`` types) with probability 0.3;
3. robot state: v0 as in ``training``, ``w0 ~ N(0, 0.3)`` clipped to +-1 rad/s;
4. the encounter:

   * ``crossing``: a conflict point U(2, 5) m down the goal line (at most the goal
     distance), reached by the robot after ``t_r = cx / U(0.6, 0.9)`` s; crosser
     speed U(0.4, 1.2) m/s, arrival ratio U(0.6, 1.4), side +-1 (as ``geometric``'s
     yield sweep: the first crosser ``ratio * t_r * v`` to the side, walking across);
     a second crosser (probability 0.5) 1.2 m further from the other side at 0.9 of
     the offset, a third (probability 0.25) 2.4 m further at 1.15 of it, aim jitter
     N(0, 5 deg);
   * ``group``: n = 2 (0.6), 3 (0.3) or 4 (0.1) members abreast across the goal line,
     spacing U(1.3, 2.4) m (span at most 4.1 m), standing (probability 0.35, U(2, 3) m
     ahead) or walking toward the robot at U(0.3, 0.9) m/s (U(2.8, 4.5) m ahead),
     lateral offset U(-1.6, 1.6) m, sideways drift N(0, 0.15) m/s, one shared group id;

5. 0-3 filler pedestrians in uniform directions (the ``training`` spot sampler);
6. the ``training`` spawn rules, sanitising, 10-pedestrian cap and reachability
   filter; an attempt whose encounter could not be placed whole, or whose goal is
   unreachable, is redrawn with ``[seed, attempt + 1]`` (at most 20, then the last
   attempt without pedestrians, meta ``fallback=True``).

Scene tags: ``category`` is ``crossing`` or ``group``; ``meta`` holds ``map_type``,
``attempt``, ``fallback`` and ``has_map``.
"""

from __future__ import annotations

import math

import numpy as np

from envs.scenarios import encounters as E
from envs.scenarios import training as T
from envs.scenarios.common import check_index
from envs.types import Scene

#: suite name -> (seed offset, encounter kind)
SUITES = {"crossing_encounters": (4_000_000, "crossing"), "group_encounters": (5_000_000, "group")}
GOAL_DISTANCE = (4.0, 7.0)
GOAL_BEARING = math.radians(20.0)
MAP_PRESENCE = 0.3
W0_STD, W0_MAX = 0.3, 1.0
FILLERS = (0, 3)
# crossing
CONFLICT_ALONG = (2.0, 5.0)
ROBOT_SPEED = (0.6, 0.9)
CROSSER_SPEED = (0.4, 1.2)
ARRIVAL_RATIO = (0.6, 1.4)
MAX_OFFSET = 6.0
SECOND_PROB, THIRD_PROB = 0.5, 0.25
CROSS_AIM_STD = math.radians(5.0)
# group
GROUP_SIZES = {2: 0.6, 3: 0.3, 4: 0.1}
GROUP_SPACING = (1.3, 2.4)
MAX_GROUP_SPAN = 4.1
STANDING_PROB = 0.35
STANDING_ALONG = (2.0, 3.0)
WALKING_ALONG = (2.8, 4.5)
GROUP_SPEED = (0.3, 0.9)
GROUP_LATERAL = 1.6
GROUP_DRIFT_STD = 0.15


def _point(pl: "T.Placement", along: float, lateral: float) -> tuple[float, float]:
    d, p = pl.d, pl.perp
    return along * d[0] + lateral * p[0], along * d[1] + lateral * p[1]


def _crossing(pl: "T.Placement") -> bool:
    """Place the crossers (all or nothing); True when placed."""
    rng = pl.rng
    cx = rng.uniform(CONFLICT_ALONG[0], min(CONFLICT_ALONG[1], max(CONFLICT_ALONG[0], pl.length)))
    t_r = cx / rng.uniform(*ROBOT_SPEED)
    v = rng.uniform(*CROSSER_SPEED)
    dy = rng.uniform(*ARRIVAL_RATIO) * t_r * v
    side = 1.0 if rng.random() < 0.5 else -1.0
    rows = [(cx, side * dy, -side)]
    if rng.random() < SECOND_PROB:
        rows.append((cx + 1.2, -0.9 * side * dy, side))
        if rng.random() < THIRD_PROB / SECOND_PROB:
            rows.append((cx + 2.4, 1.15 * side * dy, -side))
    members = []
    for along, lat, heading in rows:
        if abs(lat) > MAX_OFFSET:
            return False
        x, y = _point(pl, along, lat)
        ux, uy = T.rotate(heading * pl.perp[0], heading * pl.perp[1], rng.normal(0.0, CROSS_AIM_STD))
        state = [x, y, ux * v, uy * v]
        if not pl.admissible(*state, members):
            return False
        members.append(state)
    for s in members:
        pl.add(s)
    return True


def _group(pl: "T.Placement") -> bool:
    """Place the group (all or nothing); True when placed."""
    rng = pl.rng
    sizes = list(GROUP_SIZES)
    n = int(rng.choice(sizes, p=[GROUP_SIZES[k] for k in sizes]))
    spacing = rng.uniform(GROUP_SPACING[0], min(GROUP_SPACING[1], MAX_GROUP_SPAN / (n - 1)))
    standing = rng.random() < STANDING_PROB
    along = rng.uniform(*(STANDING_ALONG if standing else WALKING_ALONG))
    speed = 0.0 if standing else rng.uniform(*GROUP_SPEED)
    offset = rng.uniform(-GROUP_LATERAL, GROUP_LATERAL)
    drift = 0.0 if standing else rng.normal(0.0, GROUP_DRIFT_STD)
    d, p = pl.d, pl.perp
    vx, vy = -speed * d[0] + drift * p[0], -speed * d[1] + drift * p[1]
    members = []
    for i in range(n):
        x, y = _point(pl, along, offset + (i - (n - 1) / 2.0) * spacing)
        if not pl.admissible(x, y, vx, vy, members):
            return False
        members.append([x, y, vx, vy])
    pl.add_group(members, frozen=False)
    return True


_ENCOUNTERS = {"crossing": _crossing, "group": _group}


def _attempt(rng: np.random.Generator, kind: str) -> dict:
    start = E.ahead_start(rng, GOAL_DISTANCE, GOAL_BEARING, MAP_PRESENCE, W0_STD, W0_MAX)
    pl = start.pop("pl")
    placed = _ENCOUNTERS[kind](pl)
    states, groups = E.finish_draw(pl, FILLERS)
    if kind == "group" and not (groups >= 0).any():
        placed = False  # sanitising or the cap broke the group up
    return dict(category=kind, states=states, groups=groups, encounter=placed, **start)


def generate(suite: str, index: int) -> Scene:
    """Scene ``index`` (>= 0) of ``suite`` (a key of :data:`SUITES`)."""
    if suite not in SUITES:
        raise ValueError(f"unknown style-encounter suite {suite!r}; known: {sorted(SUITES)}")
    index = check_index(suite, index, None)
    offset, kind = SUITES[suite]
    return E.encounter_scene(suite, index, offset + index, lambda rng: _attempt(rng, kind))


def generate_crossing(index: int) -> Scene:
    """Scene ``index`` of ``crossing_encounters``."""
    return generate("crossing_encounters", index)


def generate_group(index: int) -> Scene:
    """Scene ``index`` of ``group_encounters``."""
    return generate("group_encounters", index)
