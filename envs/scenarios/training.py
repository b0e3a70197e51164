"""``training``: the demonstration / RL training distribution.

An unbounded, index-addressed stream: scene ``k`` is a pure function of ``k``
(seed ``2_000_000 + k``).  The robot starts at the origin heading +x; the map,
when there is one, is the 50 x 50 ego crop of 0.2 m cells (origin (-5, -5)) of
a procedural type from :mod:`envs.scenarios.maps`.

Draw order of one attempt (``np.random.default_rng([seed, attempt])``):

1. tier: at_goal 5 %, hard 60 %, medium 23 %, easy 12 %;
2. map presence: 0.85 (0.4 for at_goal);
3. goal: at_goal ``|g| ~ U(0, 0.3)``; otherwise distance U(0.3, 1) 15 %,
   U(1, 2) 15 %, U(2, 5) 50 %, U(5, 7) 20 %, direction uniform, except that a
   non-easy scene forces a goal behind the robot (angle in [pi/2, 3pi/2]) 10 %
   of the time; clipped to +-7.5 m;
4. the map (type by its probability, up to 8 tries, else no map);
5. robot state: at_goal ``v0 ~ U(0, 0.3)``, ``w0 ~ U(-0.5, 0.5)``; otherwise
   v0 = 0 w.p. 0.15, 1 w.p. 0.10, else U(0, 1), and ``w0 ~ U(-pi, pi)``;
   then (not at_goal) the static field flag (10 %: every pedestrian frozen);
6. pedestrians by tier:

   * at_goal: 0-4 random pedestrians >= 1.5 m away, 70 % of them standing;
   * hard: a threat type (default table oncoming 0.14, overtake 0.10,
     frontal 0.10, side 0.13, rear 0.04, mixed 0.10, pincer 0.06, group 0.13,
     standing_group 0.08, near_goal 0.12; corridor / doorway / room /
     narrow_passage maps use the public generator's map-aware tables), its
     encounter pedestrians, then filler pedestrians up to a count of 0-3 (30 %),
     3-7 (50 %) or 7-10 (20 %);
   * medium: 30 % a walking group of 2-3, 1-2 pedestrians near the path
     (lateral spread 1.2 m), filler as in hard;
   * easy: 0-10 random pedestrians at 0.3 x their walking speed;

7. sanitising (a pedestrian that breaks a spawn rule is re-aimed up to 8
   times, then slowed to 0.3 x, then frozen), the closest 10 kept, and the
   final reachability filter.

Encounter geometry: oncoming at ``(1 + v) t_meet`` with lateral
``N(0, 0.45)`` and 8 deg aim jitter; overtake speed U(0.15, 0.55) at gap
``(1 - v) t_catch``; timed crossings that reach the robot's path when the robot
does (``t_meet`` in [0.35, 1.6] s); walking groups of 2-4 abreast, spacing
U(0.6, 1.1), shared velocity + N(0, 0.04) per member, crossing 45 % /
oncoming 35 % / same direction 20 %; standing groups of 2-3 with spacing
U(0.7, 1.5).  Pedestrian speed N(1.34, 0.26) clipped to [0.5, 1.8].

Spawn rules: >= 0.8 m from the robot; no contact (0.5 m) with the robot start
within 0.6 s at constant velocity; >= 0.5 m from other pedestrians; inside
+-7.5 m; >= 0.3 m (a 5 x 5 cell box) from walls; the constant-velocity path
stays >= 0.15 m (a 3 x 3 box) from walls for 1.6 s.

Final filter: pedestrian discs of R_c = 0.5 m are rasterised into the map, the
free space is eroded by the robot radius (plus half a cell) and the goal must
lie in the robot's 8-connected component (:func:`maps.goal_reachable`).  A
rejected attempt is retried with the derived seed ``[seed, attempt + 1]``; after
:data:`MAX_SCENE_ATTEMPTS` rejections the last attempt is returned without its
pedestrians (meta ``fallback=True``), so generation always terminates.

Scene tags: ``category`` is the threat type as the paper's generator labels it
(``oncoming`` ... ``near_goal``, ``static_field:<threat>`` for a frozen hard
scene, ``medium``, ``static_field`` for a frozen medium scene, ``easy``,
``at_goal``); ``meta`` holds ``tier``, ``map_type`` (``none`` without a map),
``threat``, ``static_field``, ``attempt``, ``fallback``.  Pedestrian goals and
preferred speeds follow the rule of the stored scenes (:mod:`envs.scenarios.common`).

The paper's post-filter keeps >= 40 % of map scenes "non-trivial" (the straight
line to the goal crosses a wall) once 500 scenes exist.  It needs the scenes
generated before, which an index-addressed stream cannot see; ``generate(index,
non_trivial_mix=True)`` emulates it in the stationary regime (an attempt whose
map scene, not at_goal, has a clear line of sight is rejected with probability
``1 - TRIVIAL_MAP_KEEP_PROB``, calibrated to ~40 % non-trivial).  It is off for
the registered ``training`` suite because, with this generator's raw 14 %
non-trivial share, the rejections shift the declared mix a lot (measured over
3000 scenes: map scenes 82 % -> 53 %, at_goal 7 % -> 15 %).  Every scene
records ``meta["non_trivial"]``.

Accepted scenes differ slightly from the draw probabilities because rejected
attempts are redrawn whole (as in the paper's generator): over indices 0..2999,
hard 58 %, medium 21 %, easy 13 %, at_goal 7 %; a map in 82 % of scenes; 77 %
of scenes pass at the first attempt, none needed the fallback.

Deviation: the medium tier's optional group uses the abreast walking-group
sampler with 2-3 members (the public generator used an older clustered-group
sampler whose 0.4 m member spacing would overlap 0.25 m discs).
"""

from __future__ import annotations

import math
from typing import Optional

import numpy as np

from envs.scenarios import maps
from envs.scenarios.common import categorical, check_index, pedestrians_from_states
from envs.types import DEFAULT_RADIUS, Scene


SUITE = "training"
SEED_OFFSET = 2_000_000
MAX_SCENE_ATTEMPTS = 20
MAX_PLACEMENT_ATTEMPTS = 50

POSITION_BOUND = 7.5
R_CONTACT = 0.5
MIN_PED_SEPARATION = 0.5
SPAWN_MIN_DIST = 0.8
T_SPAWN_SAFE = 0.6
T_WALL_CHECK = 1.6
WALL_CHECK_STEP = 0.2
MAX_PEDESTRIANS = 10
V_MAX = 1.0
ENCOUNTER_T = (0.35, 1.6)
ONCOMING_AIM_STD = math.radians(8.0)
GROUP_VEL_STD = 0.04
GROUP_SPACING = (0.6, 1.1)
STANDING_SPACING = (0.7, 1.5)
LATERAL_SPREAD_HARD = 0.4
LATERAL_SPREAD_MEDIUM = 1.2
PED_SPEED_MEAN, PED_SPEED_STD, PED_SPEED_MIN, PED_SPEED_MAX = 1.34, 0.26, 0.5, 1.8

TIER_PROBS = {"at_goal": 0.05, "hard": 0.60, "medium": 0.23, "easy": 0.12}
MAP_PRESENCE = 0.85
MAP_PRESENCE_AT_GOAL = 0.4
STATIC_FIELD_PROB = 0.10
BEHIND_GOAL_PROB = 0.10
#: Non-trivial-goal share the paper's post-filter enforces among map scenes ...
NON_TRIVIAL_TARGET = 0.40
#: ... emulated without cross-scene state: a map scene (not at_goal) whose straight line to the goal is free is
#: kept with this probability.  Calibrated on this generator (raw share of blocked lines of sight ~0.14):
#: measured non-trivial share with the emulation 0.44 over 3000 scenes.
TRIVIAL_MAP_KEEP_PROB = 0.20
LINE_OF_SIGHT_SAMPLES = 40

#: Hard-tier threat types.
THREAT_PROBS = {"oncoming": 0.14, "overtake": 0.10, "frontal": 0.10, "side": 0.13, "rear": 0.04, "mixed": 0.10,
                "pincer": 0.06, "group": 0.13, "standing_group": 0.08, "near_goal": 0.12}
#: Map-aware threat tables of the public procedural-map generator (other map types use THREAT_PROBS).
MAP_THREAT_PROBS = {
    "corridor": {"oncoming": 0.34, "overtake": 0.20, "frontal": 0.08, "rear": 0.06, "group": 0.16,
                 "standing_group": 0.06, "near_goal": 0.10},
    "doorway": {"oncoming": 0.30, "overtake": 0.08, "frontal": 0.10, "side": 0.08, "group": 0.12,
                "standing_group": 0.14, "near_goal": 0.10, "mixed": 0.08},
    "room": {"standing_group": 0.22, "group": 0.16, "oncoming": 0.14, "frontal": 0.10, "side": 0.12,
             "near_goal": 0.16, "mixed": 0.10},
    "narrow_passage": {"oncoming": 0.24, "overtake": 0.10, "frontal": 0.12, "side": 0.12, "standing_group": 0.12,
                       "group": 0.12, "near_goal": 0.10, "mixed": 0.08},
}

_BOX5 = np.ones((5, 5), dtype=bool)  # 0.3 m clearance on 0.2 m cells: ceil(0.3/0.2) = 2 cells
_BOX3 = np.ones((3, 3), dtype=bool)  # 0.15 m clearance: 1 cell


def rotate(x: float, y: float, angle: float) -> tuple[float, float]:
    c, s = math.cos(angle), math.sin(angle)
    return c * x - s * y, s * x + c * y


class Placement:
    """Pedestrians placed so far plus the spawn-rule checks against the robot, them and the map."""

    def __init__(self, rng: np.random.Generator, grid: Optional[np.ndarray], goal: np.ndarray):
        self.rng = rng
        self.grid = grid
        self.goal = goal
        self.peds: list[list[float]] = []
        self.groups: list[int] = []
        self._next_group = 0
        if grid is not None:
            from scipy import ndimage  # imported here: keeps `import envs.scenarios` fast

            self._spot = np.pad(ndimage.binary_dilation(grid, structure=_BOX5), 2)
            self._path = np.pad(ndimage.binary_dilation(grid, structure=_BOX3), 1)
        gnorm = math.hypot(goal[0], goal[1])
        self.length = gnorm
        self.d = (goal[0] / (gnorm + 1e-6), goal[1] / (gnorm + 1e-6))
        self.perp = (-self.d[1], self.d[0])

    # -- checks --------------------------------------------------------------------------
    @staticmethod
    def _cell(x: float, y: float) -> tuple[int, int]:
        return (int(math.floor((y - maps.CROP_ORIGIN[1]) / maps.CROP_RESOLUTION)),
                int(math.floor((x - maps.CROP_ORIGIN[0]) / maps.CROP_RESOLUTION)))

    def _lookup(self, padded: np.ndarray, pad: int, x: float, y: float) -> bool:
        r, c = self._cell(x, y)
        r += pad
        c += pad
        if 0 <= r < padded.shape[0] and 0 <= c < padded.shape[1]:
            return bool(padded[r, c])
        return False

    def map_blocks(self, x: float, y: float) -> bool:
        return self.grid is not None and self._lookup(self._spot, 2, x, y)

    def spot_free(self, x: float, y: float, extra: Optional[list] = None) -> bool:
        if x * x + y * y < SPAWN_MIN_DIST ** 2:
            return False
        if not (-POSITION_BOUND <= x <= POSITION_BOUND and -POSITION_BOUND <= y <= POSITION_BOUND):
            return False
        lim = MIN_PED_SEPARATION ** 2
        for other in (self.peds, extra or ()):
            for p in other:
                if (x - p[0]) ** 2 + (y - p[1]) ** 2 < lim:
                    return False
        return not self.map_blocks(x, y)

    @staticmethod
    def spawn_safe(x: float, y: float, vx: float, vy: float) -> bool:
        """Outside 0.8 m, and no contact (0.5 m) with the robot start within 0.6 s at constant velocity."""
        if x * x + y * y < SPAWN_MIN_DIST ** 2:
            return False
        vv = vx * vx + vy * vy
        t = 0.0 if vv < 1e-9 else min(max(-(x * vx + y * vy) / vv, 0.0), T_SPAWN_SAFE)
        return math.hypot(x + vx * t, y + vy * t) >= R_CONTACT

    def path_clears_map(self, x: float, y: float, vx: float, vy: float) -> bool:
        """The constant-velocity path keeps a 3 x 3 cell box of wall clearance for 1.6 s (outside the crop: free)."""
        if self.grid is None:
            return True
        half = maps.CROP_HALF_EXTENT
        n = int(round(T_WALL_CHECK / WALL_CHECK_STEP))
        for k in range(1, n + 1):
            t = k * WALL_CHECK_STEP
            qx, qy = x + vx * t, y + vy * t
            if abs(qx) > half or abs(qy) > half:
                continue
            if self._lookup(self._path, 1, qx, qy):
                return False
        return True

    def admissible(self, x, y, vx, vy, extra=None) -> bool:
        return self.spot_free(x, y, extra) and self.spawn_safe(x, y, vx, vy) and self.path_clears_map(x, y, vx, vy)

    # -- bookkeeping ---------------------------------------------------------------------
    def add(self, state, group: int = -1) -> None:
        self.peds.append([float(v) for v in state])
        self.groups.append(group)

    def add_group(self, members: list, frozen: bool) -> None:
        if len(members) < 2:
            return
        gid = self._next_group
        self._next_group += 1
        for m in members:
            self.add([m[0], m[1], 0.0, 0.0] if frozen else m, gid)

    # -- sampling helpers ----------------------------------------------------------------
    def ped_speed(self, lo: float = PED_SPEED_MIN, hi: float = PED_SPEED_MAX) -> float:
        return float(min(max(self.rng.normal(PED_SPEED_MEAN, PED_SPEED_STD), lo), hi))

    def make_pedestrian(self, x: float, y: float, toward_robot_prob: float, static: bool) -> list[float]:
        """A pedestrian at (x, y): walking toward the robot (+-N(0, 20 deg)) w.p. ``toward_robot_prob``, else in a
        uniform direction, at a sampled walking speed; or standing."""
        if static:
            return [x, y, 0.0, 0.0]
        rng = self.rng
        if rng.random() < toward_robot_prob:
            n = math.hypot(x, y) + 1e-6
            dx, dy = rotate(-x / n, -y / n, rng.normal(0.0, math.pi / 9))
        else:
            a = rng.uniform(0.0, 2 * math.pi)
            dx, dy = math.cos(a), math.sin(a)
        s = self.ped_speed()
        return [x, y, dx * s, dy * s]

    def random_spot(self) -> Optional[tuple[float, float]]:
        rng = self.rng
        for _ in range(MAX_PLACEMENT_ATTEMPTS):
            r, th = rng.uniform(0.5, 6.0), rng.uniform(0.0, 2 * math.pi)
            x, y = r * math.cos(th), r * math.sin(th)
            if self.spot_free(x, y):
                return x, y
        return None

    def path_zone_spot(self, lateral_spread: float) -> Optional[tuple[float, float]]:
        """A spot U(1.2, 3.2) m along the path to the goal (clipped to the path), lateral N(0, spread)."""
        if self.length < 1e-3:
            return None
        hi = min(3.2, max(1.25, 0.9 * self.length))
        rng = self.rng
        d, p = self.d, self.perp
        for _ in range(MAX_PLACEMENT_ATTEMPTS):
            along = rng.uniform(min(1.2, hi - 0.05), hi)
            lat = rng.normal(0.0, lateral_spread)
            x, y = along * d[0] + lat * p[0], along * d[1] + lat * p[1]
            if self.spot_free(x, y):
                return x, y
        return None


# --------------------------------------------------------------------------------------
# encounters
# --------------------------------------------------------------------------------------
def _oncoming(pl: Placement):
    if pl.length < 1.5:
        return None
    rng, d, p = pl.rng, pl.d, pl.perp
    for _ in range(MAX_PLACEMENT_ATTEMPTS):
        speed = pl.ped_speed()
        t_meet = rng.uniform(ENCOUNTER_T[0] + 0.2, ENCOUNTER_T[1] + 0.4)
        dist = max(1.1, min((V_MAX + speed) * t_meet, pl.length + 1.0, 6.5))
        lat = rng.normal(0.0, 0.45)
        x, y = dist * d[0] + lat * p[0], dist * d[1] + lat * p[1]
        ux, uy = rotate(-d[0], -d[1], rng.normal(0.0, ONCOMING_AIM_STD))
        if pl.admissible(x, y, ux * speed, uy * speed):
            return [x, y, ux * speed, uy * speed]
    return None


def _overtake(pl: Placement):
    if pl.length < 1.2:
        return None
    rng, d, p = pl.rng, pl.d, pl.perp
    for _ in range(MAX_PLACEMENT_ATTEMPTS):
        speed = rng.uniform(0.15, 0.55)
        t_catch = rng.uniform(ENCOUNTER_T[0] + 0.3, ENCOUNTER_T[1])
        gap = max(1.05, (V_MAX - speed) * t_catch)
        lat = rng.normal(0.0, 0.3)
        x, y = gap * d[0] + lat * p[0], gap * d[1] + lat * p[1]
        ux, uy = rotate(d[0], d[1], rng.normal(0.0, ONCOMING_AIM_STD))
        if pl.admissible(x, y, ux * speed, uy * speed):
            return [x, y, ux * speed, uy * speed]
    return None


def _timed_crossing(pl: Placement):
    """A crosser that reaches the robot's path at the robot's own arrival time t_meet in [0.35, 1.6] s."""
    if pl.length < 1.0:
        return None
    rng, d, p = pl.rng, pl.d, pl.perp
    for _ in range(MAX_PLACEMENT_ATTEMPTS):
        v_nom = rng.uniform(0.6, 1.0) * V_MAX
        t_meet = rng.uniform(*ENCOUNTER_T)
        d_i = min(v_nom * t_meet, 0.9 * pl.length)
        ix, iy = d_i * d[0], d_i * d[1]
        side = -1.0 if rng.random() < 0.5 else 1.0
        speed = pl.ped_speed()
        standoff = speed * t_meet
        jitter = rng.normal(0.0, 0.2)
        x = ix + side * standoff * p[0] + jitter * d[0]
        y = iy + side * standoff * p[1] + jitter * d[1]
        tx, ty = ix - x, iy - y
        n = math.hypot(tx, ty)
        if n < 0.5:
            continue
        ux, uy = rotate(tx / n, ty / n, rng.normal(0.0, math.radians(10.0)))
        if pl.admissible(x, y, ux * speed, uy * speed):
            return [x, y, ux * speed, uy * speed]
    return None


def _rear(pl: Placement):
    """A pedestrian behind the robot walking toward a point U(0.5, 2) m ahead on its path (+-N(0, 30 deg))."""
    rng, d, p = pl.rng, pl.d, pl.perp
    for _ in range(MAX_PLACEMENT_ATTEMPTS):
        t = rng.uniform(0.5, 2.5)
        lat = rng.normal(0.0, 0.6)
        x, y = -t * d[0] + lat * p[0], -t * d[1] + lat * p[1]
        if pl.spot_free(x, y):
            return x, y
    return None


def _rear_velocity(pl: Placement, x: float, y: float) -> list[float]:
    rng, d = pl.rng, pl.d
    a = rng.uniform(0.5, 2.0)
    tx, ty = a * d[0] - x, a * d[1] - y
    n = math.hypot(tx, ty) + 1e-6
    ux, uy = rotate(tx / n, ty / n, rng.normal(0.0, math.pi / 6))
    s = pl.ped_speed()
    return [x, y, ux * s, uy * s]


def _near_goal(pl: Placement):
    rng, g = pl.rng, pl.goal
    for _ in range(MAX_PLACEMENT_ATTEMPTS):
        r, th = rng.uniform(0.7, 1.2), rng.uniform(0.0, 2 * math.pi)
        x, y = g[0] + r * math.cos(th), g[1] + r * math.sin(th)
        if pl.spot_free(x, y):
            return x, y
    return None


def _walking_group(pl: Placement, sizes: tuple[int, int]) -> list:
    """2-4 people abreast across a shared velocity, members N(0, 0.04) apart in velocity."""
    if pl.length < 1.2:
        return []
    rng, d, p = pl.rng, pl.d, pl.perp
    n = int(rng.integers(sizes[0], sizes[1] + 1))
    for _ in range(MAX_PLACEMENT_ATTEMPTS):
        speed = pl.ped_speed(0.5, 1.4)
        t_meet = rng.uniform(0.5, 1.4)
        r = rng.random()
        if r < 0.45:  # crossing
            sgn = -1.0 if rng.random() < 0.5 else 1.0
            gx, gy = rotate(sgn * p[0], sgn * p[1], rng.normal(0.0, math.radians(12.0)))
            d_i = max(1.05, rng.uniform(0.7, 1.0) * V_MAX * t_meet)
            lat = rng.normal(0.0, 0.25)
            mx, my = d_i * d[0] + lat * p[0], d_i * d[1] + lat * p[1]
            ax, ay = mx - gx * speed * t_meet, my - gy * speed * t_meet
        elif r < 0.80:  # oncoming
            gx, gy = rotate(-d[0], -d[1], rng.normal(0.0, math.radians(10.0)))
            along = max(1.3, (V_MAX + speed) * t_meet)
            lat = rng.normal(0.0, 0.25)
            ax, ay = along * d[0] + lat * p[0], along * d[1] + lat * p[1]
        else:  # same direction
            gx, gy = rotate(d[0], d[1], rng.normal(0.0, math.radians(10.0)))
            along = max(1.05, (V_MAX - speed) * t_meet + 0.5)
            lat = rng.normal(0.0, 0.25)
            ax, ay = along * d[0] + lat * p[0], along * d[1] + lat * p[1]
        lx, ly = -gy, gx
        spacing = rng.uniform(*GROUP_SPACING)
        members: list = []
        for i in range(n):
            off = (i - (n - 1) / 2.0) * spacing
            jx, jy = rng.normal(0.0, 0.07, size=2)
            wx, wy = rng.normal(0.0, GROUP_VEL_STD, size=2)
            x, y = ax + off * lx + jx, ay + off * ly + jy
            vx, vy = gx * speed + wx, gy * speed + wy
            if not pl.admissible(x, y, vx, vy, members):
                members = []
                break
            members.append([x, y, vx, vy])
        if len(members) >= 2:
            return members
    return []


def _standing_group(pl: Placement) -> list:
    """2-3 static people U(0.7, 1.5) apart near the path, 70 % of the time across it."""
    if pl.length < 1.2:
        return []
    rng, d, p = pl.rng, pl.d, pl.perp
    n = int(rng.integers(2, 4))
    for _ in range(MAX_PLACEMENT_ATTEMPTS):
        along = rng.uniform(0.9, min(2.8, 0.9 * pl.length))
        lat = rng.normal(0.0, 0.25)
        cx, cy = along * d[0] + lat * p[0], along * d[1] + lat * p[1]
        if rng.random() < 0.7:
            ux, uy = rotate(p[0], p[1], rng.normal(0.0, math.radians(20.0)))
        else:
            a = rng.uniform(0.0, 2 * math.pi)
            ux, uy = math.cos(a), math.sin(a)
        spacing = rng.uniform(*STANDING_SPACING)
        members: list = []
        for i in range(n):
            off = (i - (n - 1) / 2.0) * spacing
            jx, jy = rng.normal(0.0, 0.08, size=2)
            x, y = cx + off * ux + jx, cy + off * uy + jy
            if not pl.spot_free(x, y, members):
                members = []
                break
            members.append([x, y, 0.0, 0.0])
        if len(members) >= 2:
            return members
    return []


def _filler_count(rng: np.random.Generator) -> int:
    """0-3 (30 %), 3-7 (50 %) or 7-10 (20 %) pedestrians in total."""
    r = rng.random()
    if r < 0.30:
        return int(rng.integers(0, 4))
    if r < 0.80:
        return int(rng.integers(3, 8))
    return int(rng.integers(7, MAX_PEDESTRIANS + 1))


def _fill(pl: Placement, frozen: bool) -> None:
    for _ in range(max(0, _filler_count(pl.rng) - len(pl.peds))):
        spot = pl.random_spot()
        if spot is not None:
            pl.add(pl.make_pedestrian(*spot, toward_robot_prob=0.0, static=frozen))


def _hard(pl: Placement, threat: str, frozen: bool) -> None:
    rng = pl.rng

    def add(state):
        pl.add([state[0], state[1], 0.0, 0.0] if frozen else state)

    if threat in ("frontal", "mixed"):
        for _ in range(int(rng.integers(1, 3))):
            spot = pl.path_zone_spot(LATERAL_SPREAD_HARD)
            if spot is not None:
                pl.add(pl.make_pedestrian(*spot, toward_robot_prob=0.5, static=frozen))
    if threat in ("side", "mixed"):
        for _ in range(int(rng.integers(1, 3))):
            s = _timed_crossing(pl)
            if s is not None:
                add(s)
    if threat in ("rear", "mixed"):
        spot = _rear(pl)
        if spot is not None:
            pl.add([spot[0], spot[1], 0.0, 0.0] if frozen else _rear_velocity(pl, *spot))
    if threat == "pincer":
        for _ in range(2):
            s = _timed_crossing(pl)
            if s is not None:
                add(s)
    if threat == "group":
        for _ in range(int(rng.integers(1, 3))):
            pl.add_group(_walking_group(pl, (2, 4)), frozen)
    if threat == "oncoming":
        for _ in range(int(rng.integers(1, 3))):
            s = _oncoming(pl)
            if s is not None:
                add(s)
    if threat == "overtake":
        s = _overtake(pl)
        if s is not None and not frozen:
            pl.add(s)
    if threat == "standing_group":
        pl.add_group(_standing_group(pl), frozen=True)
    if threat == "near_goal":
        for _ in range(int(rng.integers(1, 3))):
            spot = _near_goal(pl)
            if spot is not None:
                standing = rng.random() < 0.6
                pl.add(pl.make_pedestrian(*spot, toward_robot_prob=0.0, static=standing or frozen))
        for _ in range(int(rng.integers(0, 3))):
            spot = pl.path_zone_spot(LATERAL_SPREAD_HARD)
            if spot is not None:
                pl.add(pl.make_pedestrian(*spot, toward_robot_prob=0.2, static=frozen))
    _fill(pl, frozen)


def _medium(pl: Placement, frozen: bool) -> None:
    rng = pl.rng
    if rng.random() < 0.3:
        pl.add_group(_walking_group(pl, (2, 3)), frozen)
    for _ in range(int(rng.integers(1, 3))):
        spot = pl.path_zone_spot(LATERAL_SPREAD_MEDIUM)
        if spot is not None:
            pl.add(pl.make_pedestrian(*spot, toward_robot_prob=0.2, static=frozen))
    _fill(pl, frozen)


def _easy(pl: Placement, frozen: bool) -> None:
    for _ in range(int(pl.rng.integers(0, MAX_PEDESTRIANS + 1))):
        spot = pl.random_spot()
        if spot is not None:
            s = pl.make_pedestrian(*spot, toward_robot_prob=0.0, static=frozen)
            pl.add([s[0], s[1], s[2] * 0.3, s[3] * 0.3])


def _at_goal(pl: Placement) -> None:
    for _ in range(int(pl.rng.integers(0, 5))):
        spot = pl.random_spot()
        if spot is not None and math.hypot(*spot) >= 1.5:
            standing = pl.rng.random() < 0.7
            pl.add(pl.make_pedestrian(*spot, toward_robot_prob=0.0, static=standing))


def sanitise(pl: Placement) -> None:
    """Re-aim (8 tries), slow to 0.3 x, or freeze every pedestrian that breaks a dynamic spawn rule."""
    rng = pl.rng
    for ped in pl.peds:
        x, y, vx, vy = ped
        if pl.spawn_safe(x, y, vx, vy) and pl.path_clears_map(x, y, vx, vy):
            continue
        speed = math.hypot(vx, vy)
        fixed = False
        for _ in range(8):
            a = rng.uniform(0.0, 2 * math.pi)
            tx, ty = speed * math.cos(a), speed * math.sin(a)
            if pl.spawn_safe(x, y, tx, ty) and pl.path_clears_map(x, y, tx, ty):
                ped[2], ped[3], fixed = tx, ty, True
                break
        if not fixed:
            if pl.spawn_safe(x, y, 0.3 * vx, 0.3 * vy) and pl.path_clears_map(x, y, 0.3 * vx, 0.3 * vy):
                ped[2], ped[3] = 0.3 * vx, 0.3 * vy
            else:
                ped[2], ped[3] = 0.0, 0.0


def _goal_distance(rng: np.random.Generator) -> float:
    r = rng.random()
    if r < 0.15:
        return rng.uniform(0.3, 1.0)
    if r < 0.30:
        return rng.uniform(1.0, 2.0)
    if r < 0.80:
        return rng.uniform(2.0, 5.0)
    return rng.uniform(5.0, 7.0)


def initial_speed(rng: np.random.Generator) -> float:
    r = rng.random()
    if r < 0.15:
        return 0.0
    if r < 0.25:
        return V_MAX
    return float(rng.uniform(0.0, V_MAX))


def _attempt(rng: np.random.Generator) -> dict:
    """One draw of the whole scene (see the module docstring for the order)."""
    tier = categorical(rng, TIER_PROBS)
    use_map = rng.random() < (MAP_PRESENCE_AT_GOAL if tier == "at_goal" else MAP_PRESENCE)
    if tier == "at_goal":
        dist, angle = rng.uniform(0.0, 0.3), rng.uniform(-math.pi, math.pi)
    else:
        dist = _goal_distance(rng)
        if tier != "easy" and rng.random() < BEHIND_GOAL_PROB:
            angle = rng.uniform(math.pi / 2, 3 * math.pi / 2)
            angle = angle - 2 * math.pi if angle > math.pi else angle
        else:
            angle = rng.uniform(-math.pi, math.pi)
    goal = np.clip(np.array([dist * math.cos(angle), dist * math.sin(angle)]), -POSITION_BOUND, POSITION_BOUND)
    grid, map_type = maps.sample_procedural_map(goal, rng) if use_map else (None, "none")

    if tier == "at_goal":
        v0, w0 = rng.uniform(0.0, 0.3), rng.uniform(-0.5, 0.5)
        frozen = False
    else:
        v0, w0 = initial_speed(rng), rng.uniform(-math.pi, math.pi)
        frozen = rng.random() < STATIC_FIELD_PROB

    pl = Placement(rng, grid, goal)
    threat = tier
    if tier == "at_goal":
        _at_goal(pl)
        category = "at_goal"
    elif tier == "hard":
        threat = categorical(rng, MAP_THREAT_PROBS.get(map_type, THREAT_PROBS))
        _hard(pl, threat, frozen)
        category = f"static_field:{threat}" if frozen else threat
    elif tier == "medium":
        _medium(pl, frozen)
        category = "static_field" if frozen else "medium"
    else:
        _easy(pl, frozen)
        category = "easy"

    keep = [i for i, s in enumerate(pl.peds) if not pl.map_blocks(s[0], s[1])]
    pl.peds = [pl.peds[i] for i in keep]
    pl.groups = [pl.groups[i] for i in keep]
    sanitise(pl)
    states = np.array(pl.peds, dtype=np.float64).reshape(-1, 4)
    groups = np.array(pl.groups, dtype=np.int64)
    if len(states) > MAX_PEDESTRIANS:
        order = np.argsort(np.hypot(states[:, 0], states[:, 1]), kind="stable")[:MAX_PEDESTRIANS]
        states, groups = states[order], groups[order]
    groups = clean_groups(groups)
    return dict(tier=tier, threat=threat, category=category, frozen=bool(frozen), goal=goal, grid=grid,
                map_type=map_type, v0=float(v0), w0=float(w0), states=states, groups=groups)


def clean_groups(groups: np.ndarray) -> np.ndarray:
    """Renumber group ids 0, 1, ... in order of appearance; a group left with one member becomes -1."""
    out = np.full(groups.shape, -1, dtype=np.int64)
    next_id = 0
    for gid in dict.fromkeys(int(g) for g in groups if g >= 0):
        members = groups == gid
        if members.sum() >= 2:
            out[members] = next_id
            next_id += 1
    return out


def line_of_sight_blocked(grid: Optional[np.ndarray], goal: np.ndarray) -> bool:
    """True if the straight segment from the robot to the goal crosses an occupied cell (40 samples)."""
    if grid is None:
        return False
    for k in range(LINE_OF_SIGHT_SAMPLES):
        f = k / (LINE_OF_SIGHT_SAMPLES - 1)
        if maps.point_cell_occupied(grid, (f * goal[0], f * goal[1])):
            return True
    return False


def _keep_for_mix(draw: dict, rng: np.random.Generator) -> bool:
    """The stationary form of the paper's >= 40 % non-trivial post-filter (see the module docstring)."""
    if draw["grid"] is None or draw["tier"] == "at_goal" or draw["non_trivial"]:
        return True
    return rng.random() < TRIVIAL_MAP_KEEP_PROB


def draw_reachable(draw: dict) -> bool:
    states = draw["states"]
    if len(states) == 0:
        return True  # the map alone was checked when it was drawn
    occupied = maps.empty_crop() if draw["grid"] is None else draw["grid"].copy()
    maps.draw_discs(occupied, states[:, :2], R_CONTACT, maps.CROP_RESOLUTION, maps.CROP_ORIGIN)
    return maps.goal_reachable(occupied, draw["goal"], robot_radius=DEFAULT_RADIUS)


def generate(index: int, non_trivial_mix: bool = False) -> Scene:
    """Scene ``index`` (>= 0) of the training stream (``non_trivial_mix``: see the module docstring)."""
    index = check_index(SUITE, index, None)
    seed = SEED_OFFSET + index
    draw, attempt, fallback = None, 0, False
    for attempt in range(MAX_SCENE_ATTEMPTS):
        rng = np.random.default_rng([seed, attempt])
        draw = _attempt(rng)
        draw["non_trivial"] = line_of_sight_blocked(draw["grid"], draw["goal"])
        if draw_reachable(draw) and (not non_trivial_mix or _keep_for_mix(draw, rng)):
            break
    else:
        fallback = True
        draw["states"] = np.zeros((0, 4))
        draw["groups"] = np.zeros(0, dtype=np.int64)
    meta = {"tier": draw["tier"], "map_type": draw["map_type"], "threat": draw["threat"],
            "static_field": draw["frozen"], "attempt": attempt, "fallback": fallback,
            "non_trivial": bool(draw["non_trivial"])}
    return scene_from_draw(draw, SUITE, index, seed, attempt, meta)


def scene_from_draw(draw: dict, suite: str, index: int, seed: int, attempt: int, meta: dict) -> Scene:
    """The :class:`Scene` of an accepted draw (robot at the origin heading +x; pedestrian goals and
    preferred speeds from ``[seed, attempt, 1]``); ``meta`` gains ``has_map``."""
    peds = pedestrians_from_states(draw["states"], np.random.default_rng([seed, attempt, 1]))
    grid = draw["grid"]
    return Scene(
        robot_start=np.zeros(3),
        goal=draw["goal"],
        ped_group_ids=draw["groups"],
        robot_speed=draw["v0"],
        robot_omega=draw["w0"],
        robot_radius=DEFAULT_RADIUS,
        occupancy=None if grid is None else maps.crop_map(grid),
        category=draw["category"],
        suite=suite,
        index=index,
        seed=seed,
        meta={**meta, "has_map": grid is not None},
        **peds,
    )
