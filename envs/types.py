"""Core value types shared by the simulator, the planners and the benchmark.

Everything here is a plain dataclass over numpy arrays:

* :class:`OccupancyMap` - a static occupancy grid in the world frame.
* :class:`PedestrianTracks` - recorded pedestrian tracks (e.g. ETH/UCY) that a
  scene's pedestrians replay or are seeded from.
* :class:`Scene` - everything that determines an episode (robot start and goal,
  pedestrians, optional map, optional recorded tracks, provenance tags).
  Validated on construction.
* :class:`Observation` - what a planner sees at one step.
* :class:`EpisodeLog` - the recorded episode from which every metric is computed.

Conventions: world frame, metres, seconds, radians; angles wrapped to [-pi, pi).
Occupancy grids index ``grid[row, col]`` with row <-> y and col <-> x.
"""

from __future__ import annotations

import dataclasses
import enum
from dataclasses import dataclass, field
from typing import Optional

import numpy as np

from envs.validation import check_number

#: Robot and pedestrian radius of the paper's environment.
DEFAULT_RADIUS = 0.25


class Outcome(str, enum.Enum):
    """How an episode ended (CrowdNav's info classes)."""

    RUNNING = "running"
    SUCCESS = "success"  # ReachGoal
    TIMEOUT = "timeout"
    COLLISION = "collision"  # robot-pedestrian
    COLLISION_MAP = "collision_map"  # robot-static map
    ERROR = "error"  # the planner raised or returned NaN (benchmark only)

    @property
    def is_collision(self) -> bool:
        return self in (Outcome.COLLISION, Outcome.COLLISION_MAP)


@dataclass(frozen=True)
class RobotLimits:
    """Unicycle limits of the paper (v in [0, 1], |omega| <= pi, |a| <= 1.5, |alpha| <= pi)."""

    v_max: float = 1.0
    v_min: float = 0.0
    omega_max: float = np.pi
    accel_max: float = 1.5
    alpha_max: float = np.pi


def _as_float_array(value, shape_tail: tuple, name: str) -> np.ndarray:
    arr = np.asarray(value, dtype=np.float64)
    if arr.ndim != len(shape_tail):
        raise ValueError(f"Scene.{name}: expected {len(shape_tail)}-d array, got shape {arr.shape}")
    for axis, want in enumerate(shape_tail):
        if want != -1 and arr.shape[axis] != want:
            raise ValueError(f"Scene.{name}: expected shape {shape_tail} (-1 = any), got {arr.shape}")
    bad = ~np.isfinite(arr)
    if bad.any():
        idx = tuple(int(i) for i in np.argwhere(bad)[0])
        raise ValueError(f"Scene.{name} has a non-finite value {arr[idx]!r} at index {idx}")
    return arr


@dataclass(frozen=True, eq=False)
class OccupancyMap:
    """A static occupancy grid.

    ``grid[row, col]`` is True where the cell is occupied; cell (row, col) covers
    ``x in [origin_x + col*res, origin_x + (col+1)*res)`` and the same for y with
    ``row``.  Cell centres are at ``origin + (index + 0.5) * res``.
    """

    grid: np.ndarray
    resolution: float
    origin: tuple[float, float] = (0.0, 0.0)

    def __post_init__(self):
        grid = np.asarray(self.grid).astype(bool)
        if grid.ndim != 2 or grid.shape[0] == 0 or grid.shape[1] == 0:
            raise ValueError(f"OccupancyMap.grid must be a non-empty 2-d array, got shape {grid.shape}")
        check_number(self.resolution, "OccupancyMap.resolution")
        origin = tuple(float(o) for o in self.origin)
        if len(origin) != 2 or not all(np.isfinite(origin)):
            raise ValueError(f"OccupancyMap.origin must be two finite numbers, got {self.origin!r}")
        grid.setflags(write=False)
        object.__setattr__(self, "grid", grid)
        object.__setattr__(self, "origin", origin)

    @property
    def shape(self) -> tuple[int, int]:
        return self.grid.shape

    def occupied_centres(self) -> np.ndarray:
        """World coordinates ``[M, 2]`` of the centres of all occupied cells."""
        rows, cols = np.nonzero(self.grid)
        x = self.origin[0] + (cols + 0.5) * self.resolution
        y = self.origin[1] + (rows + 0.5) * self.resolution
        return np.stack([x, y], axis=1)

    def world_to_cell(self, points: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(row, col) integer indices of the cells containing ``points [..., 2]`` (may be out of range)."""
        pts = np.asarray(points, dtype=np.float64)
        col = np.floor((pts[..., 0] - self.origin[0]) / self.resolution).astype(np.int64)
        row = np.floor((pts[..., 1] - self.origin[1]) / self.resolution).astype(np.int64)
        return row, col

    def is_occupied(self, points: np.ndarray) -> np.ndarray:
        """True where a point falls in an occupied cell (points outside the grid are free)."""
        row, col = self.world_to_cell(points)
        inside = (row >= 0) & (row < self.grid.shape[0]) & (col >= 0) & (col < self.grid.shape[1])
        out = np.zeros(row.shape, dtype=bool)
        out[inside] = self.grid[row[inside], col[inside]]
        return out

    def to_rectangles(self) -> list[tuple[float, float, float, float]]:
        """Occupied cells merged greedily into axis-aligned rectangles ``(x0, y0, x1, y1)``.

        Row runs are merged first, then runs with identical column spans on
        consecutive rows are stacked.  Used to hand the map to ORCA as polygons.
        """
        grid = self.grid
        res = self.resolution
        ox, oy = self.origin
        open_runs: dict[tuple[int, int], int] = {}  # (c0, c1) -> start row
        rects = []
        for r in range(grid.shape[0] + 1):
            runs = set()
            if r < grid.shape[0]:
                row = grid[r]
                c = 0
                n = row.shape[0]
                while c < n:
                    if row[c]:
                        c0 = c
                        while c < n and row[c]:
                            c += 1
                        runs.add((c0, c))
                    else:
                        c += 1
            for span in list(open_runs):
                if span not in runs:
                    r0 = open_runs.pop(span)
                    rects.append((ox + span[0] * res, oy + r0 * res, ox + span[1] * res, oy + r * res))
            for span in runs:
                open_runs.setdefault(span, r)
        return rects


#: How the pedestrians of a scene with recorded tracks move (:class:`PedestrianTracks`).
TRACK_MODES = ("replay", "orca_seeded")


@dataclass(frozen=True, eq=False)
class PedestrianTracks:
    """Recorded pedestrian tracks sampled every ``sample_dt`` seconds from the episode start.

    ``positions[k, j]`` is pedestrian j at time ``k * sample_dt``; j is present in
    the samples ``first[j] .. last[j]`` (one unbroken run) and its entries outside
    that run repeat the nearest recorded sample (they keep the arrays finite and
    are never used as a position).  ``ids`` are the pedestrians' ids in the
    source recording.  ``mode`` says how the simulator moves them:

    * ``"replay"``: each pedestrian follows its recorded track (linear
      interpolation between samples), appears at its first and leaves at its last
      sample, and ignores the robot and everyone else (non-reactive);
    * ``"orca_seeded"``: each pedestrian becomes an ORCA agent at its first sample,
      heading to the scene's ``ped_goals`` at its ``ped_pref_speeds``, and leaves
      once it is at its goal and its recorded last sample has passed.
    """

    sample_dt: float
    positions: np.ndarray  # (K, N, 2)
    first: np.ndarray  # (N,) int
    last: np.ndarray  # (N,) int
    ids: np.ndarray  # (N,) int
    mode: str = "replay"

    def __post_init__(self):
        check_number(self.sample_dt, "PedestrianTracks.sample_dt")
        pos = np.asarray(self.positions, dtype=np.float64)
        if pos.ndim != 3 or pos.shape[2] != 2 or pos.shape[0] < 1:
            raise ValueError(f"PedestrianTracks.positions: expected shape (K >= 1, N, 2), got {pos.shape}")
        if not np.all(np.isfinite(pos)):
            raise ValueError("PedestrianTracks.positions must be finite")
        K, n = pos.shape[:2]
        ints = {}
        for name in ("first", "last", "ids"):
            arr = np.asarray(getattr(self, name)).reshape(-1)
            if arr.shape != (n,) or (arr.size and not np.issubdtype(arr.dtype, np.integer)):
                raise ValueError(f"PedestrianTracks.{name}: expected {n} integers, got {arr.dtype} {arr.shape}")
            ints[name] = arr.astype(np.int64)
        if np.any(ints["first"] < 0) or np.any(ints["last"] >= K) or np.any(ints["first"] > ints["last"]):
            raise ValueError(f"PedestrianTracks.first/last must satisfy 0 <= first <= last < K = {K}")
        if self.mode not in TRACK_MODES:
            raise ValueError(f"PedestrianTracks.mode = {self.mode!r}: must be one of {TRACK_MODES}")
        pos.setflags(write=False)
        object.__setattr__(self, "positions", pos)
        for name, arr in ints.items():
            arr.setflags(write=False)
            object.__setattr__(self, name, arr)

    @property
    def num_samples(self) -> int:
        return int(self.positions.shape[0])

    @property
    def duration(self) -> float:
        """Time of the last sample [s]."""
        return (self.num_samples - 1) * self.sample_dt

    def present(self) -> np.ndarray:
        """``(K, N)`` bool: pedestrian j is recorded at sample k."""
        k = np.arange(self.num_samples)[:, None]
        return (k >= self.first[None, :]) & (k <= self.last[None, :])

    def with_mode(self, mode: str) -> "PedestrianTracks":
        return dataclasses.replace(self, mode=mode)

    def same_as(self, other) -> bool:
        return (isinstance(other, PedestrianTracks) and self.sample_dt == other.sample_dt and self.mode == other.mode
                and all(np.array_equal(getattr(self, k), getattr(other, k))
                        for k in ("positions", "first", "last", "ids"))
                and self.positions.shape == other.positions.shape)



@dataclass(frozen=True, eq=False)
class Scene:
    """Everything that determines one episode.

    Pedestrian arrays have length N (N may be 0).  ``ped_group_ids`` is -1 for a
    pedestrian outside any group; members of one walking or standing group share
    a non-negative id.  A standing pedestrian has zero velocity and its goal at
    its own position.

    With ``tracks`` (:class:`PedestrianTracks`, N pedestrians) the pedestrians
    come from a recording: ``ped_positions``/``ped_velocities`` are their states
    at t = 0 (for one that appears later: its first recorded position, at rest),
    ``ped_goals`` their last recorded positions and ``ped_pref_speeds`` their mean
    recorded speeds.  Only the pedestrians present at t = 0 are checked against
    the robot start, and recorded pedestrians may stand closer to each other than
    their radii.
    """

    robot_start: np.ndarray  # (3,) x, y, theta
    goal: np.ndarray  # (2,)
    ped_positions: np.ndarray  # (N, 2)
    ped_velocities: np.ndarray  # (N, 2)
    ped_goals: np.ndarray  # (N, 2)
    ped_pref_speeds: np.ndarray  # (N,)
    ped_radii: np.ndarray  # (N,)
    ped_group_ids: np.ndarray  # (N,) int
    robot_speed: float = 0.0  # v0
    robot_omega: float = 0.0  # w0
    robot_radius: float = DEFAULT_RADIUS
    occupancy: Optional[OccupancyMap] = None
    category: str = ""
    suite: str = ""
    index: int = -1
    seed: int = -1
    meta: dict = field(default_factory=dict)
    tracks: Optional[PedestrianTracks] = None

    def __post_init__(self):
        set_ = lambda k, v: object.__setattr__(self, k, v)  # noqa: E731
        set_("robot_start", _as_float_array(self.robot_start, (3,), "robot_start"))
        set_("goal", _as_float_array(self.goal, (2,), "goal"))
        pos = np.asarray(self.ped_positions, dtype=np.float64).reshape(-1, 2)
        n = pos.shape[0]
        set_("ped_positions", _as_float_array(pos, (n, 2), "ped_positions"))
        for name, shape in (("ped_velocities", (n, 2)), ("ped_goals", (n, 2))):
            arr = np.asarray(getattr(self, name), dtype=np.float64).reshape(-1, 2)
            set_(name, _as_float_array(arr, shape, name))
        for name in ("ped_pref_speeds", "ped_radii"):
            arr = np.asarray(getattr(self, name), dtype=np.float64).reshape(-1)
            set_(name, _as_float_array(arr, (n,), name))
        gid = np.asarray(self.ped_group_ids).reshape(-1)
        if gid.shape != (n,):
            raise ValueError(f"Scene.ped_group_ids: expected shape ({n},), got {gid.shape}")
        if gid.size and not np.issubdtype(gid.dtype, np.integer):
            if not np.all(np.isfinite(gid.astype(float))) or np.any(gid != np.round(gid)):
                raise ValueError(f"Scene.ped_group_ids must be integers, got {gid!r}")
        set_("ped_group_ids", gid.astype(np.int64))
        for name in ("robot_speed", "robot_omega", "robot_radius"):
            val = float(getattr(self, name))
            if not np.isfinite(val):
                raise ValueError(f"Scene.{name} has a non-finite value {val!r}")
            set_(name, val)
        if self.robot_radius <= 0:
            raise ValueError(f"Scene.robot_radius must be positive, got {self.robot_radius!r}")
        if np.any(self.ped_radii <= 0):
            i = int(np.argmax(self.ped_radii <= 0))
            raise ValueError(f"Scene.ped_radii must be positive, got {self.ped_radii[i]!r} for pedestrian {i}")
        if np.any(self.ped_pref_speeds < 0):
            i = int(np.argmax(self.ped_pref_speeds < 0))
            raise ValueError(f"Scene.ped_pref_speeds must be >= 0, got {self.ped_pref_speeds[i]!r} for pedestrian {i}")
        for arr in (self.robot_start, self.goal, self.ped_positions, self.ped_velocities, self.ped_goals,
                    self.ped_pref_speeds, self.ped_radii, self.ped_group_ids):
            arr.setflags(write=False)
        if self.tracks is not None:
            if not isinstance(self.tracks, PedestrianTracks):
                raise ValueError(f"Scene.tracks must be a PedestrianTracks or None, got {type(self.tracks).__name__}")
            if self.tracks.positions.shape[1] != n:
                raise ValueError(f"Scene.tracks holds {self.tracks.positions.shape[1]} pedestrians, the scene {n}")
        self._check_overlaps()
        self._check_map()

    # -- validation -----------------------------------------------------------------
    def _check_overlaps(self):
        rp = self.robot_start[:2]
        if self.num_pedestrians == 0:
            return
        d = np.linalg.norm(self.ped_positions - rp, axis=1)
        clear = d - (self.ped_radii + self.robot_radius)
        if self.tracks is not None:  # a recorded crowd: only who is there at t = 0, and no ped-ped check
            clear = np.where(self.tracks.first == 0, clear, np.inf)
        if np.any(clear < 0):
            i = int(np.argmin(clear))
            raise ValueError(
                f"Scene.ped_positions: pedestrian {i} at {self.ped_positions[i].tolist()} overlaps the robot start "
                f"{rp.tolist()} (centre distance {d[i]:.3f} m < {self.ped_radii[i] + self.robot_radius:.3f} m)")
        if self.num_pedestrians > 1 and self.tracks is None:
            diff = self.ped_positions[:, None, :] - self.ped_positions[None, :, :]
            dd = np.linalg.norm(diff, axis=2)
            rr = self.ped_radii[:, None] + self.ped_radii[None, :]
            np.fill_diagonal(dd, np.inf)
            bad = np.argwhere(dd < rr)
            if bad.size:
                i, j = (int(v) for v in bad[0])
                raise ValueError(
                    f"Scene.ped_positions: pedestrians {i} and {j} overlap at the start "
                    f"(centre distance {dd[i, j]:.3f} m < {rr[i, j]:.3f} m)")

    def _check_map(self):
        occ = self.occupancy
        if occ is None:
            return
        checks = [("robot_start", self.robot_start[:2]), ("goal", self.goal)]
        checks += [(f"ped_positions[{i}]", p) for i, p in enumerate(self.ped_positions)]
        for name, point in checks:
            if occ.is_occupied(point[None, :])[0]:
                raise ValueError(f"Scene.{name} = {np.round(point, 3).tolist()} lies inside an occupied map cell")

    # -- convenience ----------------------------------------------------------------
    @property
    def num_pedestrians(self) -> int:
        return int(self.ped_positions.shape[0])

    def replace(self, **changes) -> "Scene":
        """A copy with some fields changed (validated again)."""
        return dataclasses.replace(self, **changes)

    def same_as(self, other: "Scene") -> bool:
        """Exact equality of every field (used by determinism tests)."""
        for f in dataclasses.fields(self):
            a, b = getattr(self, f.name), getattr(other, f.name)
            if isinstance(a, np.ndarray):
                if a.shape != b.shape or not np.array_equal(a, b):
                    return False
            elif isinstance(a, PedestrianTracks) or isinstance(b, PedestrianTracks):
                if not (isinstance(a, PedestrianTracks) and a.same_as(b)):
                    return False
            elif isinstance(a, OccupancyMap):
                if not isinstance(b, OccupancyMap) or a.resolution != b.resolution or a.origin != b.origin \
                        or not np.array_equal(a.grid, b.grid):
                    return False
            elif a != b:
                return False
        return True


@dataclass
class Observation:
    """What a planner sees at one step, in the world frame.

    ``pedestrians[P, 4]`` holds (x, y, vx, vy) of the P nearest pedestrians, nearest
    first, zero-padded; ``pedestrian_mask[P]`` is True for real rows.
    ``local_map[50, 50]`` is an ego-frame crop (robot at the centre, +x forward =
    increasing column, +y left = increasing row, 0.2 m cells), 1 = occupied.
    """

    robot: np.ndarray  # (5,) x, y, theta, v, omega
    goal: np.ndarray  # (2,)
    pedestrians: np.ndarray  # (P, 4)
    pedestrian_mask: np.ndarray  # (P,) bool
    local_map: np.ndarray  # (50, 50) float32
    time: float
    robot_radius: float = DEFAULT_RADIUS
    pedestrian_radii: Optional[np.ndarray] = None  # (P,)
    pedestrian_group_ids: Optional[np.ndarray] = None  # (P,)
    has_map: bool = False

    @property
    def position(self) -> np.ndarray:
        return self.robot[:2]

    @property
    def heading(self) -> float:
        return float(self.robot[2])

    def ego_rotation(self) -> np.ndarray:
        """Rotation matrix R with ego = R @ (world - position)."""
        c, s = np.cos(self.heading), np.sin(self.heading)
        return np.array([[c, s], [-s, c]])

    def to_ego_points(self, points: np.ndarray) -> np.ndarray:
        """World points ``[..., 2]`` to the robot's ego frame (origin at the robot, +x along its heading)."""
        return (np.asarray(points) - self.position) @ self.ego_rotation().T

    def to_ego_vectors(self, vectors: np.ndarray) -> np.ndarray:
        return np.asarray(vectors) @ self.ego_rotation().T

    def ego_goal(self) -> np.ndarray:
        return self.to_ego_points(self.goal)

    def ego_pedestrians(self) -> np.ndarray:
        """``[P, 4]`` (x, y, vx, vy) in the ego frame; padded rows stay zero."""
        out = np.zeros_like(self.pedestrians)
        m = self.pedestrian_mask
        out[m, :2] = self.to_ego_points(self.pedestrians[m, :2])
        out[m, 2:] = self.to_ego_vectors(self.pedestrians[m, 2:])
        return out


@dataclass
class EpisodeLog:
    """A recorded episode.

    Index t = 0..T: ``robot_states[t]`` (x, y, theta, v, omega) and the pedestrian
    arrays are the state at time ``t * dt``; index t < T is the state recorded
    before the t-th action, index T the final state.  ``actions[t]`` is the (v,
    omega) the planner commanded at step t, ``applied_actions[t]`` what the
    environment executed after enforcing the limits.  ``ped_velocities[t]`` is the
    velocity each pedestrian had at time t (the one it used over step t-1).

    ``ped_active[t, j]`` (T+1, N) is False while pedestrian j is not in the scene
    (a recorded pedestrian before its first or after its last sample); its
    position then repeats the nearest one it had in the scene, its velocity is
    zero, and the metrics and drawings ignore it.  ``None`` (every log of a
    scene without recorded tracks, and every log stored before the field
    existed) means every pedestrian is present at every step.
    """

    dt: float
    robot_states: np.ndarray  # (T+1, 5)
    ped_positions: np.ndarray  # (T+1, N, 2)
    ped_velocities: np.ndarray  # (T+1, N, 2)
    ped_radii: np.ndarray  # (N,)
    ped_group_ids: np.ndarray  # (N,)
    goal: np.ndarray  # (2,)
    robot_radius: float
    actions: np.ndarray  # (T, 2) commanded
    applied_actions: np.ndarray  # (T, 2) after limits
    outcome: Outcome
    planner_latency: np.ndarray  # (T,) seconds per act() call
    category: str = ""
    suite: str = ""
    index: int = -1
    seed: int = -1
    has_map: bool = False
    error: str = ""
    faults: int = 0  # steps in which the planner caught an exception of its own and fell back (e.g. a stop)
    fault_message: str = ""  # the first such exception, "" when none
    extras: dict = field(default_factory=dict)
    ped_active: Optional[np.ndarray] = None  # (T+1, N) bool; None = all present

    @property
    def num_steps(self) -> int:
        return int(self.actions.shape[0])

    @property
    def global_time(self) -> float:
        return self.num_steps * self.dt

    @property
    def clipped_steps(self) -> int:
        """Number of steps at which the environment had to clip the commanded action."""
        return int(np.sum(np.any(np.abs(self.actions - self.applied_actions) > 1e-9, axis=1)))

    def active_mask(self) -> np.ndarray:
        """``(T+1, N)`` bool: ``ped_active``, or all True when it is None."""
        shape = np.shape(self.ped_positions)[:2]
        if self.ped_active is None:
            return np.ones(shape, dtype=bool)
        return np.asarray(self.ped_active, dtype=bool).reshape(shape)

    def save_npz(self, path) -> None:
        optional = {} if self.ped_active is None else {"ped_active": np.asarray(self.ped_active, dtype=bool)}
        np.savez_compressed(
            path, dt=self.dt, robot_states=self.robot_states, ped_positions=self.ped_positions,
            ped_velocities=self.ped_velocities, ped_radii=self.ped_radii, ped_group_ids=self.ped_group_ids,
            goal=self.goal, robot_radius=self.robot_radius, actions=self.actions,
            applied_actions=self.applied_actions, outcome=self.outcome.value,
            planner_latency=self.planner_latency, category=self.category, suite=self.suite,
            index=self.index, seed=self.seed, has_map=self.has_map, error=self.error, faults=self.faults,
            fault_message=self.fault_message, **optional)

    @classmethod
    def load_npz(cls, path) -> "EpisodeLog":
        with np.load(path, allow_pickle=False) as z:
            return cls(
                dt=float(z["dt"]), robot_states=z["robot_states"], ped_positions=z["ped_positions"],
                ped_velocities=z["ped_velocities"], ped_radii=z["ped_radii"], ped_group_ids=z["ped_group_ids"],
                goal=z["goal"], robot_radius=float(z["robot_radius"]), actions=z["actions"],
                applied_actions=z["applied_actions"], outcome=Outcome(str(z["outcome"])),
                planner_latency=z["planner_latency"], category=str(z["category"]), suite=str(z["suite"]),
                index=int(z["index"]), seed=int(z["seed"]), has_map=bool(z["has_map"]), error=str(z["error"]),
                faults=int(z["faults"]) if "faults" in z else 0,
                fault_message=str(z["fault_message"]) if "fault_message" in z else "",
                ped_active=z["ped_active"] if "ped_active" in z else None)
