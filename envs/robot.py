"""Unicycle robot kinematics with the paper's limits enforced on every command.

The environment step is CrowdNav's unicycle update: the
commanded turn rate ``omega`` gives the heading change ``r = omega * dt``, which is
applied first; the robot then moves ``v * dt`` along the new heading.  Before that,
the command is clipped to the limits of :class:`envs.types.RobotLimits`:

* ``v in [v_min, v_max]`` and ``|omega| <= omega_max``;
* ``|v - v_prev| <= accel_max * dt`` and ``|omega - omega_prev| <= alpha_max * dt``.

Clipping is not an error (every planner gets the same robot); it is recorded in the
episode log as the difference between the commanded and the applied action.  A
NaN or infinite command raises ``ValueError``.
"""

from __future__ import annotations

import math

import numpy as np

from envs.geometry import wrap_angle
from envs.types import RobotLimits


def command_bounds(v_prev: float, omega_prev: float, dt: float,
                   limits: RobotLimits) -> tuple[float, float, float, float]:
    """``(v_lo, v_hi, omega_lo, omega_hi)``: the commands reachable in one step of ``dt`` from (v_prev, omega_prev)."""
    dv = limits.accel_max * dt
    dw = limits.alpha_max * dt
    v_lo = max(limits.v_min, v_prev - dv)
    v_hi = min(limits.v_max, v_prev + dv)
    if v_lo > v_hi:  # the previous speed was outside the range (e.g. a scene's v0); move toward it
        v_lo = v_hi = min(max(v_prev, limits.v_min), limits.v_max)
    w_lo = max(-limits.omega_max, omega_prev - dw)
    w_hi = min(limits.omega_max, omega_prev + dw)
    if w_lo > w_hi:
        w_lo = w_hi = min(max(omega_prev, -limits.omega_max), limits.omega_max)
    return v_lo, v_hi, w_lo, w_hi


def enforce_limits(v: float, omega: float, v_prev: float, omega_prev: float, dt: float,
                   limits: RobotLimits) -> tuple[float, float]:
    """Clip a commanded (v, omega) to the speed, turn-rate and acceleration limits."""
    if not (math.isfinite(v) and math.isfinite(omega)):
        raise ValueError(f"action must be finite, got (v, omega) = ({v!r}, {omega!r})")
    v_lo, v_hi, w_lo, w_hi = command_bounds(v_prev, omega_prev, dt, limits)
    return float(min(max(v, v_lo), v_hi)), float(min(max(omega, w_lo), w_hi))


def unicycle_step(state: np.ndarray, v: float, omega: float, dt: float) -> np.ndarray:
    """One CrowdNav unicycle step from ``state = (x, y, theta, v, omega)`` with an applied (v, omega)."""
    theta = float(wrap_angle(state[2] + omega * dt))
    return np.array([state[0] + v * dt * math.cos(theta), state[1] + v * dt * math.sin(theta), theta, v, omega])


def unicycle_steps(state: np.ndarray, v: np.ndarray, omega: np.ndarray, dt: float) -> np.ndarray:
    """:func:`unicycle_step` for many applied commands at once: states ``[A, 5]`` after ``v [A]``, ``omega [A]``."""
    x, y, theta = (float(c) for c in state[:3])
    th = wrap_angle(theta + omega * dt)
    return np.stack([x + v * dt * np.cos(th), y + v * dt * np.sin(th), th, v, omega], axis=1)


def step_commands(state: np.ndarray, actions: np.ndarray, dt: float, limits: RobotLimits) -> np.ndarray:
    """Next states ``[A, 5]`` for commanded ``actions [A, 2]`` = (v, omega) from ``state (5,)``: the clipping
    of :func:`enforce_limits`, then the unicycle step, for every command at once."""
    v_lo, v_hi, w_lo, w_hi = command_bounds(float(state[3]), float(state[4]), dt, limits)
    v = np.clip(np.asarray(actions[:, 0], dtype=np.float64), v_lo, v_hi)
    w = np.clip(np.asarray(actions[:, 1], dtype=np.float64), w_lo, w_hi)
    return unicycle_steps(state, v, w, dt)
