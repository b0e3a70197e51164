"""Rotated joint state and one-step lookahead of CrowdNav's value-based planners.

Rotated joint state.  For every (robot, pedestrian) pair a
13-D vector in the frame whose x-axis points from the robot to its goal
(rotation ``phi = atan2(g_y - p_y, g_x - p_x)``):

* robot part (6): ``d_g`` (distance to goal), ``v_pref``, heading relative to that
  frame ``theta - phi`` (unicycle), robot radius, robot velocity ``(v_x', v_y')``;
* pedestrian part (7): relative position ``(p_x', p_y')``, velocity ``(v_x', v_y')``,
  radius ``r_h``, centre distance ``d_a`` and radius sum ``r + r_h``.

One-step lookahead (with ``query_env = false``): each discrete
action is applied to the robot with the environment's own limits
(:func:`envs.robot.enforce_limits`: speed, turn rate and both accelerations) and
unicycle update; the pedestrians move at their observed velocity; the reward of the
step is CrowdNav's (:class:`envs.crowd_env.RewardConfig`) from the swept clearance
(:func:`envs.geometry.swept_min_distance`) and the goal test, exactly as
:class:`envs.simulator.CrowdSim` computes them.
"""

from __future__ import annotations

import numpy as np

from envs.crowd_env import RewardConfig
from envs.types import Observation

#: Layout of a pair vector: robot part then pedestrian part.
SELF_DIM = 6
PAIR_DIM = 13
#: Index of the centre distance ``d_a`` inside a pair vector (LSTM-RL sorts by it).
DIST_INDEX = 11
#: Where a planner that sees no pedestrian puts one virtual, standing pedestrian (m behind the robot).
DUMMY_DISTANCE = 15.0


def step_discount(gamma: float, dt: float, v_pref: float) -> float:
    """CrowdNav's time-normalised per-step discount ``gamma ** (dt * v_pref)``."""
    return float(gamma) ** (float(dt) * float(v_pref))


def discounted_returns(rewards: np.ndarray, discount: float) -> np.ndarray:
    """``V_i = sum_{t >= i} discount^(t - i) r_t``: the imitation-learning value targets."""
    rewards = np.asarray(rewards, dtype=np.float64)
    out = np.empty_like(rewards)
    acc = 0.0
    for i in range(rewards.shape[0] - 1, -1, -1):
        acc = rewards[i] + discount * acc
        out[i] = acc
    return out


def observation_humans(obs: Observation, slots: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The observed pedestrians as ``(humans [slots, 4], radii [slots], mask [slots])``.

    With no pedestrian in view, slot 0 holds one standing virtual pedestrian
    ``DUMMY_DISTANCE`` metres behind the robot (opposite the goal), so every network has
    at least one pair to read (CrowdNav always has five humans).
    """
    peds = np.asarray(obs.pedestrians, dtype=np.float64)
    mask = np.asarray(obs.pedestrian_mask, dtype=bool)
    radii = obs.pedestrian_radii if obs.pedestrian_radii is not None else np.full(mask.shape, obs.robot_radius)
    humans = np.zeros((slots, 4))
    r = np.full(slots, float(obs.robot_radius))
    m = np.zeros(slots, dtype=bool)
    k = min(slots, int(mask.sum()))
    if k:
        idx = np.flatnonzero(mask)[:k]
        humans[:k] = peds[idx]
        r[:k] = np.asarray(radii, dtype=np.float64)[idx]
        m[:k] = True
    else:
        d = np.asarray(obs.goal, dtype=np.float64) - obs.robot[:2]
        n = float(np.hypot(d[0], d[1]))
        u = d / n if n > 1e-9 else np.array([1.0, 0.0])
        humans[0, :2] = obs.robot[:2] - DUMMY_DISTANCE * u
        m[0] = True
    return humans, r, m


def rotate_joint_state(robot: np.ndarray, goal: np.ndarray, humans: np.ndarray, human_radii: np.ndarray,
                       robot_radius: float, v_pref: float) -> tuple[np.ndarray, np.ndarray]:
    """The rotated joint state (CrowdNav's, see the module docstring) for ``M`` states at once.

    robot ``[M, 5]`` (x, y, theta, v, omega), goal ``[M, 2]`` or ``(2,)``, humans
    ``[M, N, 4]`` (x, y, vx, vy, world frame), human_radii ``[M, N]`` or ``[N]``.
    Returns ``self_state [M, 6]`` and ``pairs [M, N, 13]`` (float32).
    """
    robot = np.asarray(robot, dtype=np.float64)
    M = robot.shape[0]
    goal = np.broadcast_to(np.asarray(goal, dtype=np.float64), (M, 2))
    humans = np.asarray(humans, dtype=np.float64)
    N = humans.shape[1]
    radii = np.broadcast_to(np.asarray(human_radii, dtype=np.float64), (M, N))
    px, py, theta, v = robot[:, 0], robot[:, 1], robot[:, 2], robot[:, 3]
    dx, dy = goal[:, 0] - px, goal[:, 1] - py
    phi = np.arctan2(dy, dx)
    c, s = np.cos(phi), np.sin(phi)
    vx, vy = v * np.cos(theta), v * np.sin(theta)
    self_state = np.stack([
        np.hypot(dx, dy), np.full(M, float(v_pref)), (theta - phi + np.pi) % (2 * np.pi) - np.pi,
        np.full(M, float(robot_radius)), vx * c + vy * s, vy * c - vx * s], axis=1)
    rx = humans[..., 0] - px[:, None]
    ry = humans[..., 1] - py[:, None]
    hvx, hvy = humans[..., 2], humans[..., 3]
    cc, ss = c[:, None], s[:, None]
    human_part = np.stack([rx * cc + ry * ss, ry * cc - rx * ss, hvx * cc + hvy * ss, hvy * cc - hvx * ss,
                           radii, np.hypot(rx, ry), radii + float(robot_radius)], axis=2)
    pairs = np.concatenate([np.broadcast_to(self_state[:, None, :], (M, N, SELF_DIM)), human_part], axis=2)
    return self_state.astype(np.float32), pairs.astype(np.float32)


def lookahead_rewards(robot: np.ndarray, next_robot: np.ndarray, humans: np.ndarray, human_radii: np.ndarray,
                      mask: np.ndarray, goal: np.ndarray, robot_radius: float, goal_tolerance: float, dt: float,
                      reward: RewardConfig) -> tuple[np.ndarray, np.ndarray]:
    """Reward ``[A]`` and terminal flag ``[A]`` of moving from ``robot (5,)`` to each ``next_robot [A, 5]``
    while the pedestrians ``humans [N, 4]`` (valid where ``mask``) walk at constant velocity for ``dt``.

    Swept test as the simulator: the relative motion of robot and pedestrian over the step is a segment;
    its distance to the origin minus both radii is the clearance.  Collision first, then the goal
    (``|p' - g| < goal_tolerance``), then the discomfort penalty.
    """
    A = next_robot.shape[0]
    rew = np.zeros(A)
    terminal = np.zeros(A, dtype=bool)
    valid = np.asarray(mask, dtype=bool)
    if valid.any():
        h0 = humans[valid, :2]
        h1 = h0 + dt * humans[valid, 2:]
        r0 = robot[None, None, :2] - h0[None, :, :]  # [1, N, 2]
        r1 = next_robot[:, None, :2] - h1[None, :, :]  # [A, N, 2]
        dr = r1 - r0
        denom = np.einsum("anj,anj->an", dr, dr)
        sfrac = np.clip(np.where(denom > 1e-18, -np.einsum("anj,anj->an", np.broadcast_to(r0, dr.shape), dr)
                                 / np.maximum(denom, 1e-18), 0.0), 0.0, 1.0)
        dmin = np.linalg.norm(r0 + sfrac[..., None] * dr, axis=2)
        clearance = (dmin - (np.asarray(human_radii)[valid][None, :] + robot_radius)).min(axis=1)
    else:
        clearance = np.full(A, np.inf)
    collided = clearance < 0.0
    reached = np.hypot(next_robot[:, 0] - goal[0], next_robot[:, 1] - goal[1]) < goal_tolerance
    rew[collided] = reward.collision
    terminal |= collided
    hit_goal = reached & ~collided
    rew[hit_goal] = reward.success
    terminal |= hit_goal
    close = ~terminal & (clearance < reward.discomfort_dist)
    rew[close] = (clearance[close] - reward.discomfort_dist) * reward.discomfort_scale * dt
    return rew, terminal
