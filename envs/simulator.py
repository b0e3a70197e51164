"""The shared crowd simulator: one robot among ORCA pedestrians, optionally with a static map.

Semantics follow CrowdNav and the paper's environment:

* time step 0.25 s; an episode is truncated with ``Outcome.TIMEOUT`` at the step
  whose start time is >= ``time_limit - 1`` (24 s), checked before the collision
  and goal tests, as in CrowdNav;
* the robot is a unicycle whose commands are clipped to the limits by
  :func:`envs.robot.enforce_limits`;
* pedestrians are ORCA agents (:mod:`envs.orca`) heading to fixed goals; they do
  not see the robot unless ``robot_visible`` is set;
* robot-pedestrian collision is a swept test over the step (the minimum centre
  distance of the two straight-line motions, :func:`envs.geometry.swept_min_distance`)
  against the sum of radii; robot-map collision is the robot's swept centre
  coming closer than ``robot_radius + cell/2`` to an occupied cell centre;
* success when the robot's position after the step is within ``goal_tolerance``
  (default: the robot radius, 0.25 m) of the goal.

A pedestrian whose next position would come within ``radius + cell/2`` of an
occupied cell centre is stopped for that step (the original's wall guard).

A scene with recorded tracks (``Scene.tracks``) moves its pedestrians with the
crowd model of :mod:`envs.replay` instead (replayed or ORCA agents seeded from the
recording); its pedestrians enter and leave during the episode.  ``ped_active``
says who is in the scene: only those are observed, collide with the robot and
appear in the log's ``ped_active`` mask.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Optional

import numpy as np

from envs.geometry import segment_point_distance, swept_min_distance
from envs.orca import Obstacles, OrcaParams, orca_velocities, preferred_velocities
from envs.replay import make_crowd
from envs.robot import enforce_limits, unicycle_step
from envs.types import EpisodeLog, Observation, Outcome, RobotLimits, Scene
from envs.validation import check_fields

MAP_CROP_CELLS = 50
MAP_CROP_RESOLUTION = 0.2


@dataclass(frozen=True)
class SimConfig:
    """Environment constants (defaults: the paper's evaluation environment)."""

    dt: float = 0.25
    time_limit: float = 25.0
    goal_tolerance: Optional[float] = None  # None -> robot radius
    robot_visible: bool = False
    num_observed: int = 10  # P nearest pedestrians in the observation
    map_crop_cells: int = MAP_CROP_CELLS
    map_crop_resolution: float = MAP_CROP_RESOLUTION
    limits: RobotLimits = field(default_factory=RobotLimits)
    orca: OrcaParams = field(default_factory=OrcaParams)

    def __post_init__(self):
        check_fields(self, ("dt", "time_limit", "map_crop_resolution"))
        if self.time_limit <= 1.0 + self.dt:
            raise ValueError(f"SimConfig.time_limit must exceed 1 s + dt, got {self.time_limit!r}")
        if self.goal_tolerance is not None and not self.goal_tolerance > 0:
            raise ValueError(f"SimConfig.goal_tolerance must be positive or null, got {self.goal_tolerance!r}")
        if int(self.num_observed) < 1:
            raise ValueError(f"SimConfig.num_observed must be >= 1, got {self.num_observed!r}")
        if int(self.map_crop_cells) < 1:
            raise ValueError(f"SimConfig.map_crop_cells must be >= 1, got {self.map_crop_cells!r}")

    @property
    def timeout_time(self) -> float:
        """Start time of the step that is truncated (CrowdNav: ``time_limit - 1``)."""
        return self.time_limit - 1.0

    @property
    def max_steps(self) -> int:
        """Number of ``step`` calls after which an episode is always over."""
        return int(math.ceil(self.timeout_time / self.dt - 1e-9)) + 1


@dataclass
class StepResult:
    outcome: Outcome
    min_separation: float  # smallest swept boundary-to-boundary clearance to a pedestrian this step (inf if none)
    clipped: bool  # the command was changed by the limits

    @property
    def done(self) -> bool:
        return self.outcome is not Outcome.RUNNING


class CrowdSim:
    """One episode of the crowd environment for a given :class:`Scene`."""

    def __init__(self, scene: Scene, config: SimConfig = SimConfig()):
        self.scene = scene
        self.config = config
        self._goal_tol = config.goal_tolerance if config.goal_tolerance is not None else scene.robot_radius
        occ = scene.occupancy
        self._occ = occ
        if occ is not None:
            self._obstacles = Obstacles.from_occupancy(occ)
            self._cell_centres = occ.occupied_centres()
        else:
            self._obstacles = None
            self._cell_centres = np.zeros((0, 2))
        self._crop_offsets = self._make_crop_offsets()
        self._crowd = make_crowd(scene, config.dt, config.max_steps + 1, config.orca, config.robot_visible,
                                 config.limits.v_max, self._obstacles)
        # the wall guard holds simulated pedestrians back; replayed ones walk where they were recorded
        self._guard_walls = occ is not None and not (scene.tracks is not None and scene.tracks.mode == "replay")
        self.reset()

    # -- state --------------------------------------------------------------------------
    def reset(self) -> Observation:
        sc = self.scene
        self.robot = np.array([sc.robot_start[0], sc.robot_start[1], sc.robot_start[2], sc.robot_speed,
                               sc.robot_omega], dtype=np.float64)
        if self._crowd is None:
            self.ped_pos = sc.ped_positions.copy()
            self.ped_vel = sc.ped_velocities.copy()
            self.ped_active = np.ones(sc.num_pedestrians, dtype=bool)
        else:
            self.ped_pos, self.ped_vel, self.ped_active = self._crowd.reset()
        self.step_count = 0
        self.outcome = Outcome.RUNNING
        self._robot_hist = [self.robot.copy()]
        self._pos_hist = [self.ped_pos.copy()]
        self._vel_hist = [self.ped_vel.copy()]
        self._active_hist = [self.ped_active.copy()]
        self._actions: list[tuple[float, float]] = []
        self._applied: list[tuple[float, float]] = []
        self._latency: list[float] = []
        self._extras: dict[str, list] = {}
        return self.observation()

    @property
    def time(self) -> float:
        return self.step_count * self.config.dt

    @property
    def done(self) -> bool:
        return self.outcome is not Outcome.RUNNING

    # -- observation ----------------------------------------------------------------------
    def _make_crop_offsets(self) -> np.ndarray:
        """Ego-frame centres ``[n, n, 2]`` of the local map cells: (col - n/2 + 0.5) * res for x, rows for y."""
        n, res = self.config.map_crop_cells, self.config.map_crop_resolution
        c = (np.arange(n) - n / 2 + 0.5) * res
        xx, yy = np.meshgrid(c, c)  # xx[row, col] = x(col), yy[row, col] = y(row)
        return np.stack([xx, yy], axis=-1)

    def local_map(self, pose: Optional[np.ndarray] = None) -> np.ndarray:
        """Robot-centred ego-frame occupancy crop (float32, 1 = occupied), by sampling the world map."""
        n = self.config.map_crop_cells
        if self._occ is None:
            return np.zeros((n, n), dtype=np.float32)
        x, y, th = (self.robot[:3] if pose is None else pose[:3])
        c, s = math.cos(th), math.sin(th)
        off = self._crop_offsets
        world = np.empty_like(off)
        world[..., 0] = x + c * off[..., 0] - s * off[..., 1]
        world[..., 1] = y + s * off[..., 0] + c * off[..., 1]
        return self._occ.is_occupied(world).astype(np.float32)

    def observation(self) -> Observation:
        P = int(self.config.num_observed)
        peds = np.zeros((P, 4))
        mask = np.zeros(P, dtype=bool)
        radii = np.zeros(P)
        groups = np.full(P, -1, dtype=np.int64)
        n = self.ped_pos.shape[0]
        if n:
            d = np.linalg.norm(self.ped_pos - self.robot[:2], axis=1)
            if self._crowd is not None:  # only the pedestrians in the scene are seen
                d = np.where(self.ped_active, d, np.inf)
                order = np.argsort(d, kind="stable")[:min(P, int(self.ped_active.sum()))]
            else:
                order = np.argsort(d, kind="stable")[:P]
            k = order.shape[0]
            peds[:k, :2] = self.ped_pos[order]
            peds[:k, 2:] = self.ped_vel[order]
            mask[:k] = True
            radii[:k] = self.scene.ped_radii[order]
            groups[:k] = self.scene.ped_group_ids[order]
        return Observation(robot=self.robot.copy(), goal=self.scene.goal.copy(), pedestrians=peds,
                           pedestrian_mask=mask, local_map=self.local_map(), time=self.time,
                           robot_radius=self.scene.robot_radius, pedestrian_radii=radii,
                           pedestrian_group_ids=groups, has_map=self._occ is not None)

    # -- dynamics ---------------------------------------------------------------------------
    def _pedestrian_velocities(self) -> np.ndarray:
        sc = self.scene
        n = self.ped_pos.shape[0]
        if n == 0:
            return self.ped_vel.copy()
        pref = preferred_velocities(self.ped_pos, sc.ped_goals)
        if self.config.robot_visible:
            pos = np.vstack([self.ped_pos, self.robot[None, :2]])
            rv = self.robot[3] * np.array([math.cos(self.robot[2]), math.sin(self.robot[2])])
            vel = np.vstack([self.ped_vel, rv[None, :]])
            pref = np.vstack([pref, rv[None, :]])
            radii = np.append(sc.ped_radii, sc.robot_radius)
            speeds = np.append(sc.ped_pref_speeds, self.config.limits.v_max)
            active = np.append(np.ones(n, dtype=bool), False)
            new = orca_velocities(pos, vel, pref, radii, speeds, self.config.dt, self.config.orca,
                                  self._obstacles, active)
            return new[:n]
        return orca_velocities(self.ped_pos, self.ped_vel, pref, sc.ped_radii, sc.ped_pref_speeds,
                               self.config.dt, self.config.orca, self._obstacles)

    def _near_cells(self, a: np.ndarray, b: np.ndarray, margin: float) -> np.ndarray:
        cells = self._cell_centres
        if cells.shape[0] == 0:
            return cells
        lo = np.minimum(a, b) - margin
        hi = np.maximum(a, b) + margin
        sel = np.all((cells >= lo) & (cells <= hi), axis=1)
        return cells[sel]

    def step(self, v: float, omega: float, latency: float = 0.0, info: Optional[dict] = None) -> StepResult:
        """Advance one step with the commanded (v, omega).  Raises on NaN or after the episode ended."""
        if self.done:
            raise RuntimeError(f"episode already ended with outcome {self.outcome.value!r}; call reset()")
        v, omega = float(v), float(omega)
        cfg = self.config
        dt = cfg.dt
        v_a, w_a = enforce_limits(v, omega, self.robot[3], self.robot[4], dt, cfg.limits)
        start_time = self.time

        if self._crowd is None:
            new_vel = self._pedestrian_velocities()
            new_pos = self.ped_pos + new_vel * dt
            new_active = self.ped_active
        else:
            new_pos, new_vel, new_active = self._crowd.advance(self.step_count, self.ped_pos, self.ped_vel,
                                                               self.ped_active, self.robot)
        if self._guard_walls and new_pos.shape[0]:
            half = 0.5 * self._occ.resolution
            for i in range(new_pos.shape[0]):
                near = self._near_cells(new_pos[i], new_pos[i], self.scene.ped_radii[i] + half)
                if near.shape[0] and np.min(np.linalg.norm(near - new_pos[i], axis=1)) < \
                        self.scene.ped_radii[i] + half:
                    new_vel[i] = 0.0
                    new_pos[i] = self.ped_pos[i]

        new_robot = unicycle_step(self.robot, v_a, w_a, dt)

        # collision and goal tests on the swept motion
        min_sep = math.inf
        collided = False
        if self.ped_pos.shape[0]:
            dmin = swept_min_distance(self.robot[:2], new_robot[:2], self.ped_pos, new_pos)
            sep = dmin - (self.scene.ped_radii + self.scene.robot_radius)
            if self._crowd is not None:  # who is in the scene at the start or the end of the step
                sep = np.where(self.ped_active | new_active, sep, np.inf)
            min_sep = float(np.min(sep))
            collided = bool(np.any(sep < 0.0))
        map_collided = False
        if self._occ is not None:
            thr = self.scene.robot_radius + 0.5 * self._occ.resolution
            near = self._near_cells(self.robot[:2], new_robot[:2], thr)
            if near.shape[0]:
                map_collided = bool(np.min(segment_point_distance(self.robot[:2], new_robot[:2], near)) < thr)
        reached = float(np.linalg.norm(new_robot[:2] - self.scene.goal)) < self._goal_tol

        if start_time >= cfg.timeout_time - 1e-9:
            outcome = Outcome.TIMEOUT
        elif collided:
            outcome = Outcome.COLLISION
        elif map_collided:
            outcome = Outcome.COLLISION_MAP
        elif reached:
            outcome = Outcome.SUCCESS
        else:
            outcome = Outcome.RUNNING

        self.robot = new_robot
        self.ped_pos = new_pos
        self.ped_vel = new_vel
        self.ped_active = new_active
        self.step_count += 1
        self.outcome = outcome
        self._robot_hist.append(self.robot.copy())
        self._pos_hist.append(self.ped_pos.copy())
        self._vel_hist.append(self.ped_vel.copy())
        self._active_hist.append(self.ped_active.copy())
        self._actions.append((v, omega))
        self._applied.append((v_a, w_a))
        self._latency.append(float(latency))
        for key, val in (info or {}).items():
            self._extras.setdefault(key, []).append(val)
        clipped = abs(v - v_a) > 1e-9 or abs(omega - w_a) > 1e-9
        return StepResult(outcome=outcome, min_separation=min_sep, clipped=clipped)

    def mark_error(self, message: str) -> None:
        """End the episode as an error (the planner raised or returned NaN); used by the benchmark."""
        self.outcome = Outcome.ERROR
        self._error = message

    def log(self) -> EpisodeLog:
        """The episode so far as an :class:`EpisodeLog`."""
        sc = self.scene
        n = sc.num_pedestrians
        T = len(self._actions)
        extras = {}
        for key, vals in self._extras.items():
            try:
                extras[key] = np.asarray(vals, dtype=np.float64)
            except (TypeError, ValueError):
                extras[key] = vals
        return EpisodeLog(
            dt=self.config.dt,
            robot_states=np.asarray(self._robot_hist),
            ped_positions=np.asarray(self._pos_hist).reshape(T + 1, n, 2),
            ped_velocities=np.asarray(self._vel_hist).reshape(T + 1, n, 2),
            ped_radii=sc.ped_radii.copy(), ped_group_ids=sc.ped_group_ids.copy(), goal=sc.goal.copy(),
            robot_radius=sc.robot_radius,
            actions=np.asarray(self._actions, dtype=np.float64).reshape(T, 2),
            applied_actions=np.asarray(self._applied, dtype=np.float64).reshape(T, 2),
            outcome=self.outcome, planner_latency=np.asarray(self._latency, dtype=np.float64),
            category=sc.category, suite=sc.suite, index=sc.index, seed=sc.seed, has_map=self._occ is not None,
            error=getattr(self, "_error", ""), extras=extras,
            ped_active=None if self._crowd is None else np.asarray(self._active_hist, dtype=bool).reshape(T + 1, n))

