"""``ValueNetworkPlanner``: CADRL, LSTM-RL, SARL or RGL acting by one-step lookahead.

Each step, for every action ``a`` of CrowdNav's discrete unicycle set (1 stop + 5 speeds x
16 heading changes in [-pi/4, pi/4], :func:`envs.crowd_env.crowdnav_unicycle_actions`):

1. propagate the robot with the environment's limits and the pedestrians at their observed
   velocity for one step (:mod:`.state`; CrowdNav's ``query_env = false``: no oracle);
2. ``Q(s, a) = r(s, a) + gamma^(dt v_pref) V(s'_a)``, with ``V`` the trained value network
   of the rotated joint state ``s'_a`` and ``r`` CrowdNav's reward of the swept step
   (``Q = r`` where the step ends the episode: a collision or the goal);
3. command the argmax (epsilon-greedy during training).

All actions of all episodes of a lockstep batch go through the network in one call.
Checkpoints (``baselines/value_rl/checkpoints/<model>.pt``, written by
:mod:`baselines.value_rl.train`) carry the model name, the weights and the training
config; the planner takes its discount and action set from them.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any, Optional, Sequence

import numpy as np
import torch

from baselines.value_rl.networks import MODELS, build_value_network
from baselines.value_rl.state import lookahead_rewards, observation_humans, rotate_joint_state, step_discount
from envs.crowd_env import RewardConfig, crowdnav_unicycle_actions
from envs.robot import step_commands
from envs.types import Observation, RobotLimits
from planners.base import Planner, PlannerMetadata, SceneInfo
from planners.checkpoints import file_fingerprint

CHECKPOINT_DIR = Path(__file__).resolve().parent / "checkpoints"


def resolve_checkpoint(model: str, checkpoint: Optional[str]) -> Path:
    """``None`` -> the shipped ``checkpoints/<model>.pt``; anything else is a path.  A missing file
    raises FileNotFoundError naming the shipped checkpoints and the training command."""
    path = CHECKPOINT_DIR / f"{model}.pt" if not checkpoint else Path(str(checkpoint))
    if not path.exists():
        shipped = sorted(p.stem for p in CHECKPOINT_DIR.glob("*.pt"))
        raise FileNotFoundError(f"value-network checkpoint not found: {path}. Shipped: {shipped}; train one with "
                                f"`python -m baselines.value_rl.train model={model}`.")
    return path


def load_checkpoint(path: Path) -> dict:
    ckpt = torch.load(path, map_location="cpu", weights_only=True)
    for key in ("model", "state_dict", "config"):
        if key not in ckpt:
            raise ValueError(f"{path} is not a value-network checkpoint (no {key!r} entry)")
    return ckpt


class ValuePolicy:
    """The lookahead policy over a value network (shared by the planner and the trainer)."""

    def __init__(self, network: torch.nn.Module, gamma: float = 0.9, v_pref: float = 1.0, slots: int = 10,
                 speed_samples: int = 5, rotation_samples: int = 16, max_rotation: float = math.pi / 4,
                 dt: float = 0.25, reward: RewardConfig = RewardConfig()):
        self.network = network
        self.gamma = float(gamma)
        self.v_pref = float(v_pref)
        self.slots = int(slots)
        self.dt = float(dt)
        self.reward = reward
        self.actions = crowdnav_unicycle_actions(v_pref=self.v_pref, speed_samples=int(speed_samples),
                                                 rotation_samples=int(rotation_samples),
                                                 max_rotation=float(max_rotation), dt=self.dt)

    @property
    def discount(self) -> float:
        return step_discount(self.gamma, self.dt, self.v_pref)

    def encode(self, observations: Sequence[Observation]) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Rotated joint states of the current observations: (self [B, 6], pairs [B, N, 13], mask [B, N])."""
        hs = [observation_humans(o, self.slots) for o in observations]
        robot = np.stack([o.robot for o in observations])
        goal = np.stack([o.goal for o in observations])
        s, p = rotate_joint_state(robot, goal, np.stack([h[0] for h in hs]), np.stack([h[1] for h in hs]),
                                  float(observations[0].robot_radius), self.v_pref)
        return s, p, np.stack([h[2] for h in hs])

    def values(self, self_state: np.ndarray, pairs: np.ndarray, mask: np.ndarray) -> np.ndarray:
        with torch.no_grad():
            return self.network(torch.from_numpy(self_state), torch.from_numpy(pairs),
                                torch.from_numpy(mask)).numpy().astype(np.float64)

    def q_values(self, observations: Sequence[Observation], limits: RobotLimits,
                 goal_tolerances: Sequence[float]) -> np.ndarray:
        """``Q [B, A]`` of every discrete action for every observation (step 2 of the module docstring)."""
        A = self.actions.shape[0]
        selfs, pairs, masks, rewards, terminals = [], [], [], [], []
        for obs, tol in zip(observations, goal_tolerances):
            humans, radii, mask = observation_humans(obs, self.slots)
            nxt = step_commands(obs.robot, self.actions, self.dt, limits)
            r, term = lookahead_rewards(obs.robot, nxt, humans, radii, mask, obs.goal, float(obs.robot_radius),
                                        float(tol), self.dt, self.reward)
            moved = humans.copy()
            moved[:, :2] += self.dt * humans[:, 2:]
            s, p = rotate_joint_state(nxt, obs.goal, np.broadcast_to(moved, (A, *moved.shape)), radii,
                                      float(obs.robot_radius), self.v_pref)
            selfs.append(s), pairs.append(p), masks.append(np.broadcast_to(mask, (A, mask.shape[0])))
            rewards.append(r), terminals.append(term)
        v = self.values(np.concatenate(selfs), np.concatenate(pairs), np.ascontiguousarray(np.concatenate(masks)))
        v = v.reshape(len(observations), A)
        r, term = np.stack(rewards), np.stack(terminals)
        return r + np.where(term, 0.0, self.discount * v)

    def select(self, observations: Sequence[Observation], limits: RobotLimits, goal_tolerances: Sequence[float],
               epsilon: float = 0.0, rng: Optional[np.random.Generator] = None) -> np.ndarray:
        """Indices ``[B]`` into :attr:`actions`: the argmax of Q, or a uniform action with prob. ``epsilon``."""
        best = np.argmax(self.q_values(observations, limits, goal_tolerances), axis=1)
        if epsilon > 0.0:
            if rng is None:
                raise ValueError("an epsilon-greedy selection needs an explicit rng")
            explore = rng.random(best.shape[0]) < epsilon
            best = np.where(explore, rng.integers(0, self.actions.shape[0], best.shape[0]), best)
        return best


class ValueNetworkPlanner(Planner):
    """CADRL / LSTM-RL / SARL / RGL behind the planner interface (see the module docstring)."""

    supports_batch = True
    supports_refill = True

    def __init__(self, model: str = "sarl", checkpoint: Optional[str] = None, slots: int = 10, threads: int = 1):
        if model not in MODELS:
            raise ValueError(f"model = {model!r}; allowed: {list(MODELS)}")
        if int(slots) < 1:
            raise ValueError(f"slots = {slots!r}; allowed: an integer >= 1 (pedestrians read per step)")
        if int(threads) < 1:
            raise ValueError(f"threads = {threads!r}; allowed: an integer >= 1")
        path = resolve_checkpoint(model, checkpoint)
        ckpt = load_checkpoint(path)
        if ckpt["model"] != model:
            raise ValueError(f"{path} holds a {ckpt['model']!r} network, not {model!r}")
        self.checkpoint = path
        self.fingerprint = file_fingerprint(path)
        self.metadata = PlannerMetadata(name=model, kinematics="unicycle")
        self.threads = int(threads)
        net = build_value_network(model)
        net.load_state_dict(ckpt["state_dict"])
        net.eval()
        cfg = ckpt["config"]
        self.policy = ValuePolicy(net, gamma=cfg["gamma"], v_pref=cfg["v_pref"], slots=int(slots),
                                  speed_samples=cfg["speed_samples"], rotation_samples=cfg["rotation_samples"],
                                  max_rotation=cfg["max_rotation"], dt=cfg["dt"])
        self._infos: dict[Any, SceneInfo] = {}

    def _check_dt(self, info: SceneInfo) -> None:
        if abs(float(info.dt) - self.policy.dt) > 1e-9:
            raise ValueError(f"{self.metadata.name} was trained with dt = {self.policy.dt} s; the environment "
                             f"runs dt = {info.dt} s (allowed: the training dt)")

    def reset(self, scene_info: SceneInfo) -> None:
        self._check_dt(scene_info)
        self._infos = {None: scene_info}

    def reset_batch(self, scene_infos: Sequence[SceneInfo]) -> None:
        """Start the episodes of ``scene_infos``; episodes already running keep theirs (refills)."""
        for info in scene_infos:
            self._check_dt(info)
        self._infos.update({info.episode_id: info for info in scene_infos})

    def end_episode(self, episode_id) -> None:
        self._infos.pop(episode_id, None)

    def act(self, obs: Observation) -> tuple[float, float]:
        return self._act([obs], [self._infos[None]])[0]

    def act_batch(self, observations: Sequence[Observation], episode_ids: Sequence[Any]) -> list[tuple[float, float]]:
        return self._act(observations, [self._infos[e] for e in episode_ids])

    def _act(self, observations: Sequence[Observation], infos: Sequence[SceneInfo]) -> list[tuple[float, float]]:
        torch.set_num_threads(self.threads)
        idx = self.policy.select(observations, infos[0].limits, [i.robot_radius for i in infos])
        return [(float(self.policy.actions[k, 0]), float(self.policy.actions[k, 1])) for k in idx]
