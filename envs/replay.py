"""Pedestrians that come from a recording (:class:`envs.types.PedestrianTracks`), stepped by the simulator.

Two crowd models, picked by ``tracks.mode``:

* :class:`ReplayCrowd` - the recorded humans, non-reactive: every pedestrian
  follows its track, linearly interpolated from the recording's samples (0.4 s for
  ETH/UCY) to the simulator's step, is in the scene from its first to its last
  sample and ignores the robot, as in the data-driven evaluation of SocNavBench
  (Biswas et al. 2022) on ETH (Pellegrini et al. 2009) and UCY (Lerner et al. 2007).
* :class:`SeededOrcaCrowd` - each recorded pedestrian becomes an ORCA agent
  (van den Berg et al. 2011) with its recorded start, goal and preferred speed, so
  it reacts to the others (and to the robot when ``robot_visible``); it enters at
  its first recorded time and leaves once it stands at its goal after its last
  recorded time.

Both keep the simulator's convention for the pedestrian arrays: a pedestrian out
of the scene holds the nearest position it had in it, with zero velocity, and its
``active`` flag is False.
"""

from __future__ import annotations

import math
from typing import Optional

import numpy as np

from envs.orca import Obstacles, OrcaParams, orca_velocities, preferred_velocities
from envs.types import PedestrianTracks, Scene

#: Slack of the time comparisons (sample index units) so that a step time equal to a sample time counts as it.
_EPS = 1e-9


def replay_states(tracks: PedestrianTracks, dt: float, num_states: int):
    """The replayed crowd at times ``k * dt``, k = 0 .. num_states - 1.

    Returns positions ``(S, N, 2)``, velocities ``(S, N, 2)`` and ``active (S, N)``.
    A position is the linear interpolation of the two samples around the time
    (exactly the recorded sample at a sample time); pedestrian j is active while
    the time lies in ``[first_j, last_j] * sample_dt``.  The velocity at step k is
    the displacement over step k-1 divided by dt (the simulator's "velocity used
    over the previous step"); at a pedestrian's first active step it is the one
    over the coming step, and it is zero while inactive or for a single-sample track.
    """
    S = int(num_states)
    P = tracks.positions
    K, N = P.shape[:2]
    u = np.arange(S) * (float(dt) / tracks.sample_dt)
    i0 = np.minimum(np.floor(u + _EPS).astype(np.int64), K - 1)
    w = np.clip(u - i0, 0.0, 1.0)
    w[w < _EPS] = 0.0
    i1 = np.minimum(i0 + 1, K - 1)
    pos = (1.0 - w)[:, None, None] * P[i0] + w[:, None, None] * P[i1]
    active = (u[:, None] >= tracks.first[None, :] - _EPS) & (u[:, None] <= tracks.last[None, :] + _EPS)
    vel = np.zeros_like(pos)
    if S > 1:
        step = (pos[1:] - pos[:-1]) / float(dt)  # displacement over step k -> k+1
        both = active[1:] & active[:-1]
        vel[1:] = np.where(both[..., None], step, 0.0)
        starts = active[:-1] & ~np.vstack([np.zeros((1, N), dtype=bool), active[:-2]])  # first active step < S-1
        vel[:-1] = np.where((starts & active[1:])[..., None], step, vel[:-1])
    return pos, vel, active


class ReplayCrowd:
    """The recorded pedestrians, replayed non-reactively (positions precomputed for the whole episode)."""

    def __init__(self, scene: Scene, dt: float, num_states: int):
        self._pos, self._vel, self._active = replay_states(scene.tracks, dt, num_states)

    def reset(self):
        """(positions, velocities, active) at t = 0."""
        return self._pos[0].copy(), self._vel[0].copy(), self._active[0].copy()

    def advance(self, step: int, pos, vel, active, robot):
        """(positions, velocities, active) after step ``step`` (at time (step + 1) dt); the robot is ignored."""
        k = step + 1
        return self._pos[k].copy(), self._vel[k].copy(), self._active[k].copy()


class SeededOrcaCrowd:
    """Recorded pedestrians as ORCA agents with their recorded start, goal and preferred speed.

    Agent j enters at the first simulator step whose time is at or after its first
    sample, at its recorded (interpolated) position and velocity there; it heads to
    ``scene.ped_goals[j]`` with the preferred velocity ``(g - p) / max(|g - p|, 1) *
    v_pref`` (:func:`envs.orca.preferred_velocities` scaled by its recorded mean speed,
    so that it walks at that speed), avoiding the agents in the scene (and the robot when
    ``robot_visible``, as a neighbour that does not yield); it leaves when it is within
    its radius of its goal and its last recorded time has passed.
    """

    def __init__(self, scene: Scene, dt: float, num_states: int, params: OrcaParams, robot_visible: bool,
                 v_robot_max: float, obstacles: Optional[Obstacles]):
        pos, vel, active = replay_states(scene.tracks, dt, num_states)
        n = scene.num_pedestrians
        seen = active.any(axis=0)
        self._enter = np.where(seen, np.argmax(active, axis=0), num_states)  # step at which each agent enters
        cols = np.arange(n)
        at = np.minimum(self._enter, num_states - 1)
        self._start_pos = pos[at, cols]
        self._start_vel = vel[at, cols]
        self._last_time = scene.tracks.last * scene.tracks.sample_dt
        self._scene = scene
        self._dt = float(dt)
        self._params = params
        self._robot_visible = bool(robot_visible)
        self._v_robot_max = float(v_robot_max)
        self._obstacles = obstacles

    def reset(self):
        active = self._enter == 0
        vel = np.where(active[:, None], self._start_vel, 0.0)
        return self._start_pos.copy(), vel, active

    def advance(self, step: int, pos, vel, active, robot):
        sc = self._scene
        new_pos = pos.copy()
        new_vel = np.zeros_like(vel)
        idx = np.flatnonzero(active)
        if idx.size:
            p, v = pos[idx], vel[idx]
            pref = preferred_velocities(p, sc.ped_goals[idx], sc.ped_pref_speeds[idx])
            radii, speeds = sc.ped_radii[idx], sc.ped_pref_speeds[idx]
            if self._robot_visible:
                rv = robot[3] * np.array([math.cos(robot[2]), math.sin(robot[2])])
                out = orca_velocities(np.vstack([p, robot[None, :2]]), np.vstack([v, rv[None, :]]),
                                      np.vstack([pref, rv[None, :]]), np.append(radii, sc.robot_radius),
                                      np.append(speeds, self._v_robot_max), self._dt, self._params, self._obstacles,
                                      np.append(np.ones(idx.size, dtype=bool), False))[:idx.size]
            else:
                out = orca_velocities(p, v, pref, radii, speeds, self._dt, self._params, self._obstacles)
            new_vel[idx] = out
            new_pos[idx] = p + out * self._dt
        k = step + 1
        t = k * self._dt
        new_active = active.copy()
        at_goal = np.linalg.norm(new_pos - sc.ped_goals, axis=1) < sc.ped_radii
        leaving = active & at_goal & (t >= self._last_time - _EPS)
        new_active[leaving] = False
        new_vel[leaving] = 0.0
        entering = self._enter == k
        new_active[entering] = True
        new_pos[entering] = self._start_pos[entering]
        new_vel[entering] = self._start_vel[entering]
        return new_pos, new_vel, new_active


def make_crowd(scene: Scene, dt: float, num_states: int, params: OrcaParams, robot_visible: bool,
               v_robot_max: float, obstacles: Optional[Obstacles]):
    """The crowd model of a scene with recorded tracks (``scene.tracks.mode``); None for an ORCA scene."""
    tracks = scene.tracks
    if tracks is None:
        return None
    span = (int(num_states) - 1) * float(dt)
    if span > tracks.duration + _EPS * tracks.sample_dt:
        raise ValueError(f"the scene's recorded tracks cover {tracks.duration:.2f} s, the episode can last "
                         f"{span:.2f} s: use a shorter time_limit or longer tracks")
    if tracks.mode == "replay":
        return ReplayCrowd(scene, dt, num_states)
    return SeededOrcaCrowd(scene, dt, num_states, params, robot_visible, v_robot_max, obstacles)
