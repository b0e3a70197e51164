"""Observations (:class:`envs.types.Observation`) to the input tensors of each network.

* ``dsrnn`` (DS-RNN's observation): robot node ``(px, py, radius, gx, gy, v_pref, theta)`` and the
  temporal edge ``(vx, vy)`` in the world frame; spatial edges = pedestrian position minus robot
  position (world frame, no velocity) in stable slots (:mod:`.tracking`).
* ``height`` (HEIGHT's observation): robot node ``(px, py, gx, gy, theta)`` with the robot velocity
  appended; the pedestrians' relative position and velocity rotated into the robot frame, nearest
  first; optionally an obstacle-only lidar scan ray-cast in the local map crop (for scenes with walls).
* ``navistar`` (NaviSTAR's tokens): one token per agent ``[x, y, type one-hot]`` relative to the robot -
  the robot ``[0, 0, 1, 0]``, each pedestrian ``[dx, dy, 0, 1]`` (stable slots) and the goal
  ``[gx - px, gy - py, 1, 0]`` - with their visibility mask, and DS-RNN's robot node.

With ``goal_frame`` the robot node's ``(gx, gy)`` is the goal's offset from the robot, ``(gx - px, gy - py)``,
instead of the absolute goal (a deviation from the originals: in our scenes start and goal lie anywhere in a
15 m square, and the offset spares the network learning the subtraction).

:class:`ObservationEncoder` keeps the per-episode slot memory, keyed by any hashable episode key.
"""

from __future__ import annotations

import math
from typing import Hashable, Sequence

import numpy as np

from baselines.crowdnav_rl.tracking import SlotState, assign_slots, to_slots
from envs.types import Observation

KINDS = ("dsrnn", "height", "navistar")
#: Tracked slot kinds: the networks with a per-pedestrian history.
TRACKED = ("dsrnn", "navistar")


def robot_velocity(robot: np.ndarray) -> np.ndarray:
    """World-frame velocity ``v (cos theta, sin theta)`` of robot states ``[B, 5]``."""
    return np.stack([robot[:, 3] * np.cos(robot[:, 2]), robot[:, 3] * np.sin(robot[:, 2])], axis=1)


def lidar_scan(local_map: np.ndarray, resolution: float, beams: int, max_range: float, step: float = 0.1
               ) -> np.ndarray:
    """Range ``[beams]`` of the first occupied cell along each beam (angles ``2 pi k / beams`` from the
    heading) in the ego-frame crop (+x = column, +y = row, robot at the centre); ``max_range`` if none."""
    n = local_map.shape[0]
    ang = 2.0 * math.pi * np.arange(beams) / beams
    r = np.arange(step, max_range + 1e-9, step)
    x = r[None, :] * np.cos(ang)[:, None]
    y = r[None, :] * np.sin(ang)[:, None]
    col = np.floor(x / resolution + n / 2).astype(np.int64)
    row = np.floor(y / resolution + n / 2).astype(np.int64)
    inside = (col >= 0) & (col < n) & (row >= 0) & (row < n)
    hit = np.zeros_like(inside)
    hit[inside] = local_map[row[inside], col[inside]] > 0.5
    first = np.where(hit.any(axis=1), hit.argmax(axis=1), -1)
    return np.where(first >= 0, r[np.maximum(first, 0)], max_range).astype(np.float32)


class ObservationEncoder:
    """Builds one network kind's inputs for a batch of observations (module docstring)."""

    def __init__(self, kind: str, slots: int = 10, dt: float = 0.25, v_pref: float = 1.0, lidar_beams: int = 0,
                 lidar_range: float = 5.0, map_resolution: float = 0.2, goal_frame: bool = False):
        if kind not in KINDS:
            raise ValueError(f"kind = {kind!r}; allowed: {list(KINDS)}")
        self.kind = kind
        self.slots = int(slots)
        self.dt = float(dt)
        self.v_pref = float(v_pref)
        self.lidar_beams = int(lidar_beams)
        self.lidar_range = float(lidar_range)
        self.map_resolution = float(map_resolution)
        self.goal_frame = bool(goal_frame)
        self._memory: dict[Hashable, SlotState] = {}

    def begin(self, key: Hashable) -> None:
        """A new episode under ``key`` (forgets the slots it held)."""
        self._memory[key] = SlotState.empty(self.slots)

    def end(self, key: Hashable) -> None:
        self._memory.pop(key, None)

    def _slotted(self, observations: Sequence[Observation], keys: Sequence[Hashable]):
        peds = np.zeros((len(observations), self.slots, 4))
        mask = np.zeros((len(observations), self.slots), dtype=bool)
        for b, (obs, key) in enumerate(zip(observations, keys)):
            rows = np.asarray(obs.pedestrians, dtype=np.float64)[:self.slots]
            m = np.asarray(obs.pedestrian_mask, dtype=bool)[:self.slots]
            if self.kind in TRACKED:
                state = self._memory.get(key)
                if state is None:
                    raise KeyError(f"episode key {key!r} was not begun (call begin first)")
                slot_of_row, self._memory[key] = assign_slots(state, rows, m, self.dt)
                peds[b], mask[b] = to_slots(rows, slot_of_row, self.slots)
            else:
                k = rows.shape[0]
                peds[b, :k], mask[b, :k] = rows * m[:, None], m
        return peds, mask

    def encode(self, observations: Sequence[Observation], keys: Sequence[Hashable]) -> dict[str, np.ndarray]:
        """Float32 arrays, batch first, in the order of ``observations``."""
        robot = np.stack([o.robot for o in observations]).astype(np.float64)
        goal = np.stack([o.goal for o in observations]).astype(np.float64)
        radius = np.array([o.robot_radius for o in observations])
        peds, mask = self._slotted(observations, keys)
        vel = robot_velocity(robot)
        m = mask[..., None]
        out: dict[str, np.ndarray] = {"pedestrian_mask": mask.astype(np.float32)}
        # goal_frame: the goal as an offset from the robot in place of the absolute goal
        node_goal = goal - robot[:, :2] if self.goal_frame else goal
        if self.kind in ("dsrnn", "navistar"):
            gx, gy = node_goal[:, 0], node_goal[:, 1]
            out["robot_node"] = np.stack([robot[:, 0], robot[:, 1], radius, gx, gy,
                                          np.full(len(radius), self.v_pref), robot[:, 2]], axis=1)
            rel = (peds[..., :2] - robot[:, None, :2]) * m
        if self.kind == "dsrnn":
            out["temporal_edge"] = vel
            out["spatial_edges"] = rel
        elif self.kind == "navistar":
            B = robot.shape[0]
            tokens = np.zeros((B, self.slots + 2, 4))
            tokens[:, 0, 2] = 1.0
            tokens[:, 1:-1, :2] = rel
            tokens[:, 1:-1, 3] = mask
            tokens[:, -1, :2] = goal - robot[:, :2]
            tokens[:, -1, 2] = 1.0
            out["agent_tokens"] = tokens
            out["token_mask"] = np.concatenate([np.ones((B, 1)), mask, np.ones((B, 1))], axis=1).astype(np.float32)
        elif self.kind == "height":
            c, s = np.cos(robot[:, 2])[:, None], np.sin(robot[:, 2])[:, None]
            dx, dy = peds[..., 0] - robot[:, None, 0], peds[..., 1] - robot[:, None, 1]
            vx, vy = peds[..., 2], peds[..., 3]
            out["spatial_edges"] = np.stack([c * dx + s * dy, c * dy - s * dx, c * vx + s * vy, c * vy - s * vx],
                                            axis=-1) * m
            out["robot_node"] = np.concatenate([robot[:, :2], node_goal, robot[:, 2:3], vel], axis=1)
            if self.lidar_beams:
                out["lidar"] = np.stack([lidar_scan(o.local_map, self.map_resolution, self.lidar_beams,
                                                    self.lidar_range) for o in observations])
        return {k: v.astype(np.float32) for k, v in out.items()}
