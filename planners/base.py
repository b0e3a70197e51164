"""The planner interface every navigation method implements.

A planner is any object with ``reset`` and ``act``; subclassing :class:`Planner`
is optional but gives the default ``act_batch`` and metadata.  The benchmark
calls, per episode::

    planner.reset(scene_info)           # once, before the first step
    v, omega = planner.act(obs)         # every 0.25 s step

and, when the planner defines it and several episodes run in lockstep,
``planner.act_batch([obs_1, ..., obs_B], episode_ids)`` once per step for all of
them.  ``act`` returns the commanded forward speed ``v`` [m/s] and turn rate
``omega`` [rad/s] for the next environment step; the environment clips them to
the robot's limits and records both.
"""

from __future__ import annotations

import abc
from dataclasses import dataclass, field
from typing import Any, Optional, Protocol, Sequence, runtime_checkable

import numpy as np

from envs.types import Observation, OccupancyMap, RobotLimits

STYLE_AXES = ("prox", "pass", "yield", "group")


@dataclass
class SceneInfo:
    """What a planner may know about an episode before it starts.

    ``occupancy`` is the full static map in the world frame (None when the scene
    has none).  ``ped_goals`` are the pedestrians' true goals: privileged
    information that only planners documented as privileged (SICNav) may read.
    """

    goal: np.ndarray
    robot_radius: float
    dt: float
    limits: RobotLimits
    occupancy: Optional[OccupancyMap] = None
    ped_goals: Optional[np.ndarray] = None
    ped_radii: Optional[np.ndarray] = None
    seed: int = 0
    episode_id: Any = None
    category: str = ""
    extras: dict = field(default_factory=dict)

    @classmethod
    def from_scene(cls, scene, sim_config, seed: int = 0, episode_id: Any = None) -> "SceneInfo":
        """What a planner may know of ``scene`` (an ``envs.types.Scene``) simulated under ``sim_config``
        (anything with ``dt`` and ``limits``, e.g. ``envs.simulator.SimConfig``), with the planner seed
        ``seed`` and the episode's id."""
        return cls(goal=scene.goal.copy(), robot_radius=scene.robot_radius, dt=sim_config.dt, limits=sim_config.limits,
                   occupancy=scene.occupancy, ped_goals=scene.ped_goals.copy(), ped_radii=scene.ped_radii.copy(),
                   seed=seed, episode_id=episode_id, category=scene.category,
                   extras={"suite": scene.suite, "index": scene.index})


@dataclass(frozen=True)
class PlannerMetadata:
    name: str
    kinematics: str = "unicycle"  # "unicycle" or "holonomic (tracked by a unicycle controller)"
    stochastic: bool = False
    privileged: bool = False  # reads SceneInfo.ped_goals


@runtime_checkable
class PlannerProtocol(Protocol):
    def reset(self, scene_info: SceneInfo) -> None: ...

    def act(self, obs: Observation) -> tuple[float, float]: ...


class Planner(abc.ABC):
    """Convenience base class.  Subclasses implement :meth:`reset` and :meth:`act`.

    Stateful planners that support lockstep batching override :meth:`act_batch`
    and keep one state per ``episode_id``; the default loops over ``act`` and is
    only valid for planners without per-episode state, so stateful planners that
    do not override it are run one episode at a time by the evaluator
    (``supports_batch = False``).  With ``supports_refill = True`` the evaluator
    starts a new episode (``reset_batch`` with its one ``SceneInfo``) while the others
    keep running, and calls :meth:`end_episode` when one ends; ``reset_batch`` must
    then add episodes rather than replace the running ones.

    Stochastic planners draw from ``SceneInfo.seed`` (a function of the run seed and
    the episode's own suite and index) and their own step count only, so an episode
    gives the same result alone and in any batch.

    ``fingerprint`` (optional): a short string naming state that the planner's config
    does not, such as the content hash of a weights file; the evaluator adds it to the
    job's config hash, so results of different weights are never mixed in one store.
    """

    metadata = PlannerMetadata(name="planner")
    supports_batch = False
    supports_refill = False
    fingerprint: Optional[str] = None

    @abc.abstractmethod
    def reset(self, scene_info: SceneInfo) -> None:
        """Prepare for a new episode."""

    @abc.abstractmethod
    def act(self, obs: Observation) -> tuple[float, float]:
        """Commanded (v, omega) for the next environment step."""

    def reset_batch(self, scene_infos: Sequence[SceneInfo]) -> None:
        """Reset for several episodes run in lockstep (only called when ``supports_batch``)."""
        raise TypeError(f"{type(self).__name__} does not support lockstep batching (supports_batch = False)")

    def act_batch(self, observations: Sequence[Observation], episode_ids: Sequence[Any]) -> list[tuple[float, float]]:
        """One action per observation, for episodes run in lockstep (only called when ``supports_batch``)."""
        raise TypeError(f"{type(self).__name__} does not support lockstep batching (supports_batch = False)")

    def end_episode(self, episode_id) -> None:
        """A lockstep episode ended: release its state (default: nothing to release)."""

    def startup_note(self) -> Optional[str]:
        """What a slow first step waits for (e.g. compiling kernels), shown while it runs; None if nothing."""
        return None

    def last_plan(self) -> Optional[np.ndarray]:
        """The planned world-frame trajectory ``[T, 2]`` of the last ``act`` call, if any."""
        return None

    def step_info(self) -> dict:
        """Per-step diagnostics of the last ``act`` call (stage latencies, fallbacks); merged into the log.

        Numeric entries are logged per step.  A ``fault`` entry (a non-empty string) reports an exception
        the planner caught itself and recovered from; the benchmark counts such steps per episode (column
        ``faults``, with the first message in ``fault_message``), so that no exception goes unseen."""
        return {}


def validate_style(style, name: str = "style") -> np.ndarray:
    """Check a style vector: four values (prox, pass, yield, group), each in [-1, 1].

    Accepts a sequence of length 4 or a mapping with keys from ``STYLE_AXES``
    (missing keys are 0).  Raises ``ValueError`` naming the bad key or value.
    """
    if isinstance(style, dict) or hasattr(style, "keys"):
        unknown = [k for k in style.keys() if k not in STYLE_AXES]
        if unknown:
            raise ValueError(f"{name}: unknown style axis {unknown[0]!r}; allowed axes are {list(STYLE_AXES)}")
        values = [float(style.get(k, 0.0)) for k in STYLE_AXES]
    else:
        values = [float(v) for v in style]
        if len(values) != len(STYLE_AXES):
            raise ValueError(f"{name}: expected {len(STYLE_AXES)} values {list(STYLE_AXES)}, got {len(values)}")
    arr = np.asarray(values, dtype=np.float64)
    for axis, v in zip(STYLE_AXES, arr):
        if not np.isfinite(v) or v < -1.0 or v > 1.0:
            raise ValueError(f"{name}.{axis} = {v!r} is outside the allowed range [-1, 1]")
    return arr
