"""``geometric`` (500) and ``geometric_100``: the paper's style test set.

Common setup: the robot starts at (0, 0) heading +x with v0 = 0.6, w0 = 0; the
goal is (6, 0).  Pedestrians are constant-velocity states ``[x, y, vx, vy]``
turned into Scene pedestrians by :func:`envs.scenarios.common.pedestrians_from_states`
(goal along the velocity, preferred speed ``max(speed, 0.2)``, standing if the
speed is <= 0.05).  The ``U(5, 10)`` of each goal is drawn from
``np.random.default_rng(1_000_000 + index)``.

Parametric sweeps (loops nested in the order written; each candidate is kept
only if no pedestrian starts within 1.8 m of the robot and, moving at constant
velocity, every pedestrian is at least 3.66 m from the goal at t = 24 s):

* **group** (160, tag ``group``): n = 2 with spacing {1.35, 1.5, 1.8, 2.1, 2.4},
  n = 3 with {1.35, 1.5, 1.8}, n = 4 with 1.35 (span <= 4.1 m); speed
  {0, 0.4, 0.8} toward the robot (vx = -speed); distance {2.2, 2.6} if the
  speed is 0 else {3.0, 3.6, 4.2}; lateral offset {0, 0.9, -0.9, 1.5, -1.5};
  orientation "headon" (vy = 0) or "oblique" (vy = 0.25).  Members abreast at
  ``y = offset + (i - (n-1)/2) * spacing``.  A head-on line needs |offset| >= 0.9
  and n <= 2.  One shared group id.  threat ``group_head_on`` / ``stationary_group``.
* **yield** (130, tag ``yield``): conflict point cx {2.5, 3.5, 4.5}, robot
  arrival ``cx / 0.8``; arrival ratio {0.7, 0.85, 1.0, 1.15, 1.3}; speed
  {0.5, 0.8, 1.1}; side {+1, -1}; 1-3 crossers.  First crosser at
  ``(cx, side*dy)`` with ``dy = ratio * cx/0.8 * speed``, velocity ``(0, -side*v)``;
  second at ``(cx + 1.2, -0.9 side dy)`` moving ``+side*v``; third at
  ``(cx + 2.4, 1.15 side dy)`` moving ``-side*v``; candidates with ``|dy| > 6`` are
  dropped.  threat ``cutoff``.
* **passing** (110, tag ``passing``): offset {-0.3, -0.15, 0, 0.15, 0.3},
  distance {3, 4, 5, 6}, speed {0.5, 0.8, 1.1}, 1-3 oncoming: the first at
  ``(d, offset)`` with ``(-v, 0)``, the second at ``(d + 1.8, -offset)`` with 0.9 v,
  the third at ``(d + 3.4, 1.5 offset)`` with 0.8 v.  threat ``head_on``.
* **overtaking** (60, tag ``overtaking``): lead speed {0, 0.35, 0.5, 0.6} along +x;
  distance {2.0, 2.3} if standing else {2.2, 2.8, 3.4, 4.0}; lateral {-0.3, 0, 0.3};
  drift vy {-0.18, 0, 0.18} (standing leads only with 0); 1-3 agents, the second
  at ``(d + 1.5, lat + 0.35)``, the third at ``(d + 3.0, lat - 0.30)``, all with the
  lead's velocity.  threat ``sneak_up``.
* **corridor** (40, tag ``corridor``, the only scenes with a map): corridor
  half-width {2.8, 3.2, 3.6} (:func:`envs.scenarios.maps.corridor_map`, length
  20 m, walls 0.3 m, 0.1 m cells); squeeze clearance tight {1.35, 1.65}; lane at
  ``|y| = (half_w - 0.5) - 0.5 - tight - 0.12``, kept if the open side
  ``|y| - 0.5 + (half_w - 0.5) >= 1.8``; side {+1, -1}; 1-4 single-file agents at
  ``x = d0 + 1.4 i``, lateral jitter -0.12 / +0.12 alternating; speed {0.5, 0.8};
  start distance d0 {3.5, 5.0}.  threat ``corridor_head_on``.

A candidate whose pedestrian states (rounded to 1 mm) and map flag repeat one
already kept by an earlier category is dropped, so all 500 scenes are distinct.

**Thinning.**  Each category's candidate list (in sweep order) of length ``n``
is reduced to its target count ``m`` by keeping the candidates at positions
``floor(k (n - 1) / (m - 1) + 1/2)`` for ``k = 0 .. m-1``: evenly spaced, first
and last included, and distinct because the step ``(n - 1)/(m - 1) >= 1``.
``geometric_100`` applies the same rule to each category's kept scenes
(32 / 26 / 22 / 12 / 8) and returns those scenes unchanged except for
``suite``, ``index`` (position in geometric_100) and
``meta["geometric_index"]`` (the source index in ``geometric``).
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass
from typing import Optional

import numpy as np

from envs.scenarios.common import check_index, pedestrians_from_states
from envs.scenarios.maps import corridor_map
from envs.types import DEFAULT_RADIUS, Scene

SUITE = "geometric"
SUITE_100 = "geometric_100"
SEED_OFFSET = 1_000_000

GOAL = (6.0, 0.0)
ROBOT_V0 = 0.6
V_NOMINAL = 0.8  # robot speed used for the conflict timing of the yield sweep
MIN_SPAWN_DISTANCE = 1.8
GOAL_KEEPOUT = 3.66
KEEPOUT_TIME = 24.0
R_CONTACT = 0.5
MAX_GROUP_SPAN = 4.1
CORRIDOR_WALL_MARGIN = 0.5
CORRIDOR_MIN_FAR = 1.8
CORRIDOR_LANE_JITTER = 0.12
CORRIDOR_LENGTH = 20.0
CORRIDOR_RESOLUTION = 0.1

#: (category tag, target count in geometric, target count in geometric_100), in index order.
CATEGORIES: tuple[tuple[str, int, int], ...] = (
    ("group", 160, 32),
    ("yield", 130, 26),
    ("passing", 110, 22),
    ("overtaking", 60, 12),
    ("corridor", 40, 8),
)
SIZE = sum(c[1] for c in CATEGORIES)
SIZE_100 = sum(c[2] for c in CATEGORIES)


@dataclass(frozen=True)
class _Spec:
    """One parametric scene: pedestrian states plus its provenance."""

    category: str
    threat_type: str
    name: str
    states: tuple[tuple[float, float, float, float], ...]
    group: bool = False
    corridor_half_width: Optional[float] = None


# --------------------------------------------------------------------------------------
# guarantees
# --------------------------------------------------------------------------------------
def _far_from_robot(states) -> bool:
    return all(math.hypot(s[0], s[1]) >= MIN_SPAWN_DISTANCE for s in states)


def _goal_free_at_end(states) -> bool:
    gx, gy = GOAL
    return all(math.hypot(s[0] + s[2] * KEEPOUT_TIME - gx, s[1] + s[3] * KEEPOUT_TIME - gy) >= GOAL_KEEPOUT
               for s in states)


def _admissible(states) -> bool:
    return _far_from_robot(states) and _goal_free_at_end(states)


# --------------------------------------------------------------------------------------
# sweeps
# --------------------------------------------------------------------------------------
def _group_sweep() -> list[_Spec]:
    out = []
    for n, spacings in ((2, (1.35, 1.5, 1.8, 2.1, 2.4)), (3, (1.35, 1.5, 1.8)), (4, (1.35,))):
        for spacing in spacings:
            if (n - 1) * spacing > MAX_GROUP_SPAN:
                continue
            for speed in (0.0, 0.4, 0.8):
                for dist in ((2.2, 2.6) if speed == 0.0 else (3.0, 3.6, 4.2)):
                    for offset in (0.0, 0.9, -0.9, 1.5, -1.5):
                        for orient, vy in (("headon", 0.0), ("oblique", 0.25)):
                            if orient == "headon" and (abs(offset) < 0.9 or n >= 3):
                                continue
                            states = tuple((dist, offset + (i - (n - 1) / 2) * spacing, -speed, vy)
                                           for i in range(n))
                            if not _admissible(states):
                                continue
                            out.append(_Spec(
                                "group", "group_head_on" if speed > 0 else "stationary_group",
                                f"G_n{n}_s{spacing:.2f}_d{dist:.1f}_v{speed:.1f}_off{offset:+.1f}_{orient}",
                                states, group=True))
    return out


def _yield_sweep() -> list[_Spec]:
    out = []
    for cx in (2.5, 3.5, 4.5):
        t_robot = cx / V_NOMINAL
        for ratio in (0.7, 0.85, 1.0, 1.15, 1.3):
            for v in (0.5, 0.8, 1.1):
                for side in (1.0, -1.0):
                    for n in (1, 2, 3):
                        dy = ratio * t_robot * v
                        states = [(cx, side * dy, 0.0, -side * v)]
                        if n >= 2:
                            states.append((cx + 1.2, -side * dy * 0.9, 0.0, side * v))
                        if n >= 3:
                            states.append((cx + 2.4, side * dy * 1.15, 0.0, -side * v))
                        if abs(dy) > 6.0 or not _admissible(states):
                            continue
                        out.append(_Spec("yield", "cutoff",
                                         f"Y_cx{cx:.1f}_r{ratio:.2f}_v{v:.1f}_{'L' if side > 0 else 'R'}_n{n}",
                                         tuple(states)))
    return out


def _passing_sweep() -> list[_Spec]:
    out = []
    for offset in (-0.3, -0.15, 0.0, 0.15, 0.3):
        for dist in (3.0, 4.0, 5.0, 6.0):
            for v in (0.5, 0.8, 1.1):
                for n in (1, 2, 3):
                    states = [(dist, offset, -v, 0.0)]
                    if n >= 2:
                        states.append((dist + 1.8, -offset, -v * 0.9, 0.0))
                    if n >= 3:
                        states.append((dist + 3.4, offset * 1.5, -v * 0.8, 0.0))
                    if not _admissible(states):
                        continue
                    out.append(_Spec("passing", "head_on", f"P_o{offset:+.2f}_d{dist:.1f}_v{v:.1f}_n{n}",
                                     tuple(states)))
    return out


def _overtaking_sweep() -> list[_Spec]:
    out = []
    for v_lead in (0.0, 0.35, 0.5, 0.6):
        for dist in ((2.0, 2.3) if v_lead == 0.0 else (2.2, 2.8, 3.4, 4.0)):
            for lat in (-0.3, 0.0, 0.3):
                for drift in (-0.18, 0.0, 0.18):
                    if v_lead == 0.0 and drift != 0.0:
                        continue
                    for n in (1, 2, 3):
                        states = [(dist, lat, v_lead, drift)]
                        if n >= 2:
                            states.append((dist + 1.5, lat + 0.35, v_lead, drift))
                        if n >= 3:
                            states.append((dist + 3.0, lat - 0.30, v_lead, drift))
                        if not _admissible(states):
                            continue
                        out.append(_Spec("overtaking", "sneak_up",
                                         f"X_v{v_lead:.2f}_d{dist:.1f}_y{lat:+.2f}_dr{drift:+.2f}_n{n}",
                                         tuple(states)))
    return out


def _corridor_sweep() -> list[_Spec]:
    out = []
    for half_w in (2.8, 3.2, 3.6):
        inner = half_w - CORRIDOR_WALL_MARGIN
        for tight in (1.35, 1.65):
            lane = inner - R_CONTACT - tight - CORRIDOR_LANE_JITTER
            if lane <= 0 or lane - R_CONTACT + inner < CORRIDOR_MIN_FAR:
                continue
            for side in (1.0, -1.0):
                for n in (1, 2, 3, 4):
                    for v in (0.5, 0.8):
                        for d0 in (3.5, 5.0):
                            states = tuple(
                                (d0 + 1.4 * i,
                                 side * lane + (CORRIDOR_LANE_JITTER if i % 2 else -CORRIDOR_LANE_JITTER),
                                 -v, 0.0)
                                for i in range(n))
                            if not _admissible(states):
                                continue
                            out.append(_Spec(
                                "corridor", "corridor_head_on",
                                f"COR_hw{half_w:.1f}_{'L' if side > 0 else 'R'}_t{tight:.2f}_n{n}_v{v:.1f}_d{d0:.1f}",
                                states, corridor_half_width=half_w))
    return out


_SWEEPS = {"group": _group_sweep, "yield": _yield_sweep, "passing": _passing_sweep,
           "overtaking": _overtaking_sweep, "corridor": _corridor_sweep}


def thin_evenly(n: int, m: int) -> list[int]:
    """Positions ``floor(k (n-1)/(m-1) + 1/2)``, k = 0..m-1: m distinct, evenly spread indices of range(n)."""
    if m > n:
        raise ValueError(f"thin_evenly: cannot keep {m} of {n} candidates")
    if m <= 0:
        raise ValueError(f"thin_evenly: target count must be positive, got {m}")
    if m == 1:
        return [0]
    step = (n - 1) / (m - 1)
    return [int(math.floor(k * step + 0.5)) for k in range(m)]


@functools.lru_cache(maxsize=1)
def _specs() -> tuple[_Spec, ...]:
    """The 500 kept specs in index order (pure function of the constants above; memoised)."""
    seen: set = set()
    kept: list[_Spec] = []
    for category, target, _ in CATEGORIES:
        pool = []
        for spec in _SWEEPS[category]():
            sig = (np.round(np.asarray(spec.states), 3).tobytes(), spec.corridor_half_width is not None)
            if sig in seen:
                continue
            seen.add(sig)
            pool.append(spec)
        if len(pool) < target:
            raise RuntimeError(f"geometric: category {category!r} has {len(pool)} candidates, needs {target}")
        kept.extend(pool[i] for i in thin_evenly(len(pool), target))
    return tuple(kept)


@functools.lru_cache(maxsize=1)
def _index_100() -> tuple[int, ...]:
    """geometric_100 position -> geometric index."""
    out = []
    start = 0
    for _, target, target_100 in CATEGORIES:
        out.extend(start + i for i in thin_evenly(target, target_100))
        start += target
    return tuple(out)


@functools.lru_cache(maxsize=4)
def _corridor(half_width: float):
    return corridor_map(half_width, length=CORRIDOR_LENGTH, resolution=CORRIDOR_RESOLUTION)


def category_pool_sizes() -> dict[str, int]:
    """Number of admissible candidates per category before thinning (for documentation / tests)."""
    seen: set = set()
    sizes = {}
    for category, _, _ in CATEGORIES:
        count = 0
        for spec in _SWEEPS[category]():
            sig = (np.round(np.asarray(spec.states), 3).tobytes(), spec.corridor_half_width is not None)
            if sig not in seen:
                seen.add(sig)
                count += 1
        sizes[category] = count
    return sizes


def generate(index: int) -> Scene:
    """Scene ``index`` (0..499) of the geometric style set."""
    index = check_index(SUITE, index, SIZE)
    spec = _specs()[index]
    seed = SEED_OFFSET + index
    rng = np.random.default_rng(seed)
    peds = pedestrians_from_states(spec.states, rng)
    n = len(spec.states)
    occupancy = None if spec.corridor_half_width is None else _corridor(spec.corridor_half_width)
    meta = {"threat_type": spec.threat_type, "name": spec.name}
    if spec.corridor_half_width is not None:
        meta["corridor_half_width"] = spec.corridor_half_width
    return Scene(
        robot_start=np.array([0.0, 0.0, 0.0]),
        goal=np.array(GOAL),
        ped_group_ids=np.zeros(n, dtype=np.int64) if spec.group else np.full(n, -1, dtype=np.int64),
        robot_speed=ROBOT_V0,
        robot_omega=0.0,
        robot_radius=DEFAULT_RADIUS,
        occupancy=occupancy,
        category=spec.category,
        suite=SUITE,
        index=index,
        seed=seed,
        meta=meta,
        **peds,
    )


def generate_100(index: int) -> Scene:
    """Scene ``index`` (0..99) of the stratified subset: the geometric scene it was chosen from."""
    index = check_index(SUITE_100, index, SIZE_100)
    source = _index_100()[index]
    scene = generate(source)
    return scene.replace(suite=SUITE_100, index=index, meta={**scene.meta, "geometric_index": source})
