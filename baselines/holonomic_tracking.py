"""Track a desired holonomic (world-frame) velocity with the unicycle robot.

The SFM and ORCA baselines are holonomic planners; the paper evaluates them on
the unicycle robot ("adapted to unicycle dynamics", SFM and ORCA with a 0.15 m
safety inflation).  This module turns a desired velocity ``v_des = (vx, vy)`` into
a command ``(v, omega)`` that the environment will not need to clip.  The
environment (``envs.robot``) rotates first, ``theta' = theta + omega dt``, then
moves ``v dt`` along ``theta'``, after clipping to ``v in [v_min, v_max]``,
``|omega| <= omega_max``, ``|v - v_prev| <= accel_max dt`` and
``|omega - omega_prev| <= alpha_max dt``.

Controller, with heading error ``e = wrap(atan2(vy, vx) - theta)``:

* **turn rate** - the fastest turn towards ``v_des`` that can still be braked to
  zero without overshooting: ``omega* dt + omega*^2 / (2 alpha_max) = |e|``, i.e.
  ``omega* = alpha_max (sqrt(dt^2 + 2 |e| / alpha_max) - dt)``; ``omega =
  sign(e) min(omega*, omega_max)``, then clipped to the reachable interval
  ``omega_prev +- alpha_max dt``;
* **speed** - the component of ``v_des`` along the heading the robot will have
  after this step's rotation, ``v = |v_des| max(cos(e - omega dt), 0)``, clipped to
  ``[v_min, v_max]`` and to ``v_prev +- accel_max dt``.

Both clips use the environment's own :func:`envs.robot.enforce_limits`, so the
command is exactly what the environment applies.

A desired speed below ``1e-6`` m/s means "stop": the robot brakes its speed and
turn rate as fast as the limits allow and holds its heading.

:class:`HolonomicTrackedPlanner` is the shared :class:`planners.base.Planner` base of
those baselines: a subclass only says which world-frame velocity it wants
(``desired_velocity``); the base tracks it and handles lockstep batching.
"""

from __future__ import annotations

import abc

import math
from dataclasses import dataclass
from typing import Any, Optional, Sequence

import numpy as np

from envs.robot import enforce_limits
from envs.types import DEFAULT_RADIUS, Observation, RobotLimits
from envs.validation import check_number
from planners.base import Planner, SceneInfo

#: Below this desired speed the heading target is undefined and the robot stops.
STOP_SPEED = 1e-6


def _wrap(angle: float) -> float:
    return (angle + math.pi) % (2.0 * math.pi) - math.pi


def brake_turn_rate(heading_error: float, dt: float, alpha_max: float, omega_max: float) -> float:
    """Largest turn rate towards ``heading_error`` that can be stopped without overshoot (module docstring)."""
    e = abs(float(heading_error))
    if e == 0.0:
        return 0.0
    w = alpha_max * (math.sqrt(dt * dt + 2.0 * e / alpha_max) - dt)
    return math.copysign(min(w, omega_max), heading_error)


def track_holonomic_velocity(v_des, robot_state, dt: float, limits: RobotLimits = RobotLimits()
                             ) -> tuple[float, float]:
    """Unicycle command ``(v, omega)`` that follows the world-frame velocity ``v_des``.

    ``robot_state = (x, y, theta, v, omega)`` is the current state (as in
    ``Observation.robot``).  The result satisfies every limit of ``limits``
    (speed, turn rate, and the acceleration limits relative to the state's v and
    omega), so the environment applies it unchanged.
    """
    vd = np.asarray(v_des, dtype=np.float64).reshape(-1)
    st = np.asarray(robot_state, dtype=np.float64).reshape(-1)
    if vd.shape != (2,) or not np.all(np.isfinite(vd)):
        raise ValueError(f"v_des must be two finite numbers, got {v_des!r}")
    if st.shape[0] < 5 or not np.all(np.isfinite(st[:5])):
        raise ValueError(f"robot_state must be (x, y, theta, v, omega) with finite values, got {robot_state!r}")
    if not (math.isfinite(dt) and dt > 0):
        raise ValueError(f"dt must be positive, got {dt!r}")
    theta, v_prev, w_prev = float(st[2]), float(st[3]), float(st[4])
    speed = math.hypot(vd[0], vd[1])
    if speed < STOP_SPEED:
        return enforce_limits(0.0, 0.0, v_prev, w_prev, dt, limits)
    err = _wrap(math.atan2(vd[1], vd[0]) - theta)
    # the turn rate the environment will actually apply (the speed does not affect it)
    _, omega = enforce_limits(0.0, brake_turn_rate(err, dt, limits.alpha_max, limits.omega_max), v_prev, w_prev,
                              dt, limits)
    v = speed * max(math.cos(_wrap(err - omega * dt)), 0.0)
    return enforce_limits(v, omega, v_prev, w_prev, dt, limits)


# ---------------------------------------------------------------------------------------------
# A planner base for holonomic methods tracked by the unicycle
# ---------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class EpisodeContext:
    """What a holonomic planner keeps per episode (all read-only): the scene info and its prepared map."""

    info: SceneInfo
    prepared: Any = None  # planner-specific, e.g. ORCA obstacles or SFM wall rectangles


class HolonomicTrackedPlanner(Planner):
    """Base of the holonomic baselines: ``desired_velocity`` -> :func:`track_holonomic_velocity`.

    Subclasses implement :meth:`desired_velocity` (world-frame velocity from one
    observation) and may override :meth:`prepare` (per-episode, e.g. the static map).
    Everything per episode lives in an :class:`EpisodeContext`, so lockstep batching
    (``reset_batch`` / ``act_batch``, keyed by ``SceneInfo.episode_id``) is a loop.
    """

    supports_batch = True
    supports_refill = True

    def __init__(self):
        self._context: Optional[EpisodeContext] = None
        self._batch: dict = {}
        self._last_v_des: Optional[np.ndarray] = None

    # -- hooks ------------------------------------------------------------------------------
    def prepare(self, scene_info: SceneInfo) -> Any:
        """Per-episode preparation (default: nothing)."""
        return None

    @abc.abstractmethod
    def desired_velocity(self, obs: Observation, context: EpisodeContext) -> np.ndarray:
        """The holonomic velocity (2,) the method wants for this step (world frame)."""

    # -- Planner API ------------------------------------------------------------------------
    def _make_context(self, scene_info: SceneInfo) -> EpisodeContext:
        if not isinstance(scene_info, SceneInfo):
            raise ValueError(f"scene_info must be a SceneInfo, got {type(scene_info).__name__}")
        if not (math.isfinite(scene_info.dt) and scene_info.dt > 0):
            raise ValueError(f"SceneInfo.dt must be positive, got {scene_info.dt!r}")
        return EpisodeContext(info=scene_info, prepared=self.prepare(scene_info))

    def reset(self, scene_info: SceneInfo) -> None:
        self._context = self._make_context(scene_info)
        self._last_v_des = None

    def act(self, obs: Observation) -> tuple[float, float]:
        if self._context is None:
            raise RuntimeError(f"{type(self).__name__}.act called before reset()")
        return self._act(obs, self._context)

    def reset_batch(self, scene_infos: Sequence[SceneInfo]) -> None:
        """Start the episodes of ``scene_infos``; episodes already running keep their context (refills)."""
        batch = {}
        for info in scene_infos:
            ctx = self._make_context(info)
            if info.episode_id in batch:
                raise ValueError(f"reset_batch: duplicate SceneInfo.episode_id {info.episode_id!r}")
            batch[info.episode_id] = ctx
        self._batch.update(batch)

    def end_episode(self, episode_id) -> None:
        self._batch.pop(episode_id, None)

    def act_batch(self, observations: Sequence[Observation], episode_ids: Sequence[Any]) -> list[tuple[float, float]]:
        if len(observations) != len(episode_ids):
            raise ValueError(f"act_batch: {len(observations)} observations but {len(episode_ids)} episode ids")
        out = []
        for obs, eid in zip(observations, episode_ids):
            if eid not in self._batch:
                raise ValueError(f"act_batch: unknown episode id {eid!r} (not in the last reset_batch)")
            out.append(self._act(obs, self._batch[eid]))
        self._last_v_des = None  # per-step diagnostics are per episode; not reported for a batch
        return out

    def _act(self, obs: Observation, context: EpisodeContext) -> tuple[float, float]:
        v_des = np.asarray(self.desired_velocity(obs, context), dtype=np.float64)
        self._last_v_des = v_des
        info = context.info
        return track_holonomic_velocity(v_des, obs.robot, info.dt, info.limits)

    def step_info(self) -> dict:
        if self._last_v_des is None:
            return {}
        return {"v_des_x": float(self._last_v_des[0]), "v_des_y": float(self._last_v_des[1])}


def observed_pedestrians(obs: Observation) -> tuple[np.ndarray, np.ndarray]:
    """The valid pedestrian rows ``[K, 4]`` (x, y, vx, vy) and their radii ``[K]`` (default radius if unknown)."""
    mask = np.asarray(obs.pedestrian_mask, dtype=bool)
    peds = np.asarray(obs.pedestrians, dtype=np.float64)[mask]
    if obs.pedestrian_radii is None:
        radii = np.full(peds.shape[0], DEFAULT_RADIUS)
    else:
        radii = np.asarray(obs.pedestrian_radii, dtype=np.float64)[mask]
    return peds, radii


def robot_velocity(obs: Observation) -> np.ndarray:
    """World-frame velocity of the unicycle robot, ``v (cos theta, sin theta)``."""
    th, v = float(obs.robot[2]), float(obs.robot[3])
    return np.array([v * math.cos(th), v * math.sin(th)])


def check_nonnegative(name: str, value) -> float:
    """``value`` as a float if it is a finite number >= 0 (:func:`envs.validation.check_number`)."""
    return float(check_number(value, name, strict=False))


def check_positive(name: str, value) -> float:
    """``value`` as a float if it is a finite number > 0 (:func:`envs.validation.check_number`)."""
    return float(check_number(value, name))
