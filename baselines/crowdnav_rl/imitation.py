"""Behaviour cloning from the ORCA robot, with DAgger rounds: the warm start of the recurrent PPO networks.

The expert is :class:`baselines.orca_planner.OrcaPlanner` (RVO2 with a 0.15 m safety inflation), a
holonomic planner: its desired velocity is exactly the networks' holonomic action, and the simulator
executes it through the same unicycle tracking.  Only successful expert episodes are kept.  The
network's Gaussian mean is fitted to the expert velocity by mean squared error over whole episodes
(back-propagation through time from the zero state), mini-batches of padded episodes.  A DAgger round
(Ross et al. 2011) runs the cloned network itself, labels every state it visits with the expert's
velocity there, and adds those episodes to the data before cloning again.
"""

from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np
import torch

from baselines.crowdnav_rl.crowds import clip_speed, training_scene
from baselines.crowdnav_rl.features import ObservationEncoder
from baselines.crowdnav_rl.policy import RecurrentPolicy, to_tensors
from baselines.crowdnav_rl.recurrent import RecurrentActorCritic
from baselines.holonomic_tracking import EpisodeContext, track_holonomic_velocity
from envs.simulator import CrowdSim, SimConfig
from envs.types import Outcome
from planners.base import SceneInfo


@dataclass
class Demo:
    """One expert episode: encoded inputs ``[T, ...]`` and the expert velocities ``[T, 2]``."""

    inputs: dict
    velocities: np.ndarray


def collect_orca_demos(episodes: int, first_seed: int, encoder: ObservationEncoder, config: SimConfig,
                       safety_inflation: float = 0.15, noise_std: float = 0.0, seed: int = 0
                       ) -> tuple[list[Demo], dict]:
    """Run the ORCA robot on ``episodes`` training scenes; returns the successful ones and the outcome rates.

    With ``noise_std > 0`` the executed velocity is the expert's plus Gaussian noise (scaled back to
    norm <= 1 m/s) while the label stays the expert's own velocity (DART, Laskey et al. 2017): the robot's
    current velocity then no longer predicts the label, so the cloned network cannot just continue its
    own motion (the "copycat" shortcut of behaviour cloning with history)."""
    from baselines.orca_planner import OrcaPlanner

    expert = OrcaPlanner(safety_inflation=safety_inflation)
    rng = np.random.default_rng(seed)
    demos, outcomes = [], []
    for k in range(int(episodes)):
        scene = training_scene(first_seed + k)
        sim = CrowdSim(scene, config)
        info = SceneInfo.from_scene(scene, config, k, k)
        ctx = EpisodeContext(info=info, prepared=expert.prepare(info))
        encoder.begin(k)
        steps, targets = [], []
        while not sim.done:
            obs = sim.observation()
            v = np.asarray(expert.desired_velocity(obs, ctx), dtype=np.float64)
            steps.append(encoder.encode([obs], [k]))
            targets.append(v)
            executed = clip_speed(v + rng.normal(scale=noise_std, size=2), 1.0) if noise_std > 0 else v
            sim.step(*track_holonomic_velocity(executed, obs.robot, config.dt, config.limits))
        encoder.end(k)
        outcomes.append(sim.outcome)
        if sim.outcome is Outcome.SUCCESS:
            inputs = {key: np.concatenate([s[key] for s in steps]) for key in steps[0]}
            demos.append(Demo(inputs, np.asarray(targets, dtype=np.float32)))
    n = max(1, len(outcomes))
    return demos, {"expert_sr": sum(o is Outcome.SUCCESS for o in outcomes) / n,
                   "expert_cr": sum(o.is_collision for o in outcomes) / n, "demos": len(demos)}


def collect_dagger(policy: RecurrentPolicy, episodes: int, first_seed: int, encoder: ObservationEncoder,
                   config: SimConfig, safety_inflation: float = 0.15, batch: int = 50) -> tuple[list[Demo], dict]:
    """Episodes driven by ``policy`` (deterministic, ``batch`` in lockstep), every state labelled with the ORCA
    robot's velocity; all of them are returned, with the policy's outcome rates."""
    from baselines.orca_planner import OrcaPlanner

    expert = OrcaPlanner(safety_inflation=safety_inflation)
    demos, outcomes = [], []
    for lo in range(0, int(episodes), batch):
        keys = list(range(lo, min(int(episodes), lo + batch)))
        sims = {k: CrowdSim(training_scene(first_seed + k), config) for k in keys}
        ctxs = {}
        for k in keys:
            info = SceneInfo.from_scene(sims[k].scene, config, k, k)
            ctxs[k] = EpisodeContext(info=info, prepared=expert.prepare(info))
            encoder.begin(k)
        policy.begin(keys)
        steps = {k: [] for k in keys}
        labels = {k: [] for k in keys}
        running = list(keys)
        while running:
            obs = [sims[k].observation() for k in running]
            vel = policy.velocities(obs, running)
            for k, o, v in zip(running, obs, vel):
                steps[k].append(encoder.encode([o], [k]))
                labels[k].append(np.asarray(expert.desired_velocity(o, ctxs[k]), dtype=np.float64))
                sims[k].step(*track_holonomic_velocity(v, o.robot, config.dt, config.limits))
            for k in [k for k in running if sims[k].done]:
                policy.end(k)
                encoder.end(k)
                outcomes.append(sims[k].outcome)
                demos.append(Demo({key: np.concatenate([s[key] for s in steps[k]]) for key in steps[k][0]},
                                  np.asarray(labels[k], dtype=np.float32)))
            running = [k for k in running if not sims[k].done]
    n = max(1, len(outcomes))
    return demos, {"policy_sr": sum(o is Outcome.SUCCESS for o in outcomes) / n,
                   "policy_cr": sum(o.is_collision for o in outcomes) / n, "demos": len(demos)}


def used_slots(demo: Demo) -> int:
    """One more than the last pedestrian slot a demo ever fills (0 without pedestrians)."""
    occupied = np.flatnonzero(demo.inputs["pedestrian_mask"].any(axis=0))
    return int(occupied[-1]) + 1 if occupied.size else 0


#: Inputs whose axis 1 is the pedestrian slot (cut to the slots a batch uses).
SLOT_KEYS = ("pedestrian_mask", "spatial_edges")


def pad_batch(demos: list[Demo]) -> tuple[dict, torch.Tensor, torch.Tensor]:
    """Time-major padded inputs ``[T, B, ...]``, targets ``[T, B, 2]`` and the valid-step mask ``[T, B]``.

    Networks whose pedestrians come only as ``spatial_edges`` (DS-RNN, HEIGHT) get the slot axis cut to
    the slots the batch uses: the empty slots are masked and change nothing, so this only saves time."""
    T = max(d.velocities.shape[0] for d in demos)
    B = len(demos)
    cut = "spatial_edges" in demos[0].inputs
    K = max(1, max(used_slots(d) for d in demos)) if cut else None
    inputs = {}
    for key, first in demos[0].inputs.items():
        tail = first.shape[1:]
        if cut and key in SLOT_KEYS:
            tail = (K, *tail[1:])
        arr = np.zeros((T, B, *tail), dtype=np.float32)
        for b, d in enumerate(demos):
            x = d.inputs[key][:, :K] if cut and key in SLOT_KEYS else d.inputs[key]
            arr[:d.velocities.shape[0], b] = x
        inputs[key] = arr
    target = np.zeros((T, B, 2), dtype=np.float32)
    valid = np.zeros((T, B), dtype=np.float32)
    for b, d in enumerate(demos):
        target[:d.velocities.shape[0], b] = d.velocities
        valid[:d.velocities.shape[0], b] = 1.0
    return to_tensors(inputs), torch.from_numpy(target), torch.from_numpy(valid)


def behaviour_cloning(net: RecurrentActorCritic, demos: list[Demo], epochs: int, batch_episodes: int, lr: float,
                      seed: int, log=None) -> dict:
    """Fit the Gaussian mean to the expert velocities (module docstring); returns the last epoch's loss."""
    if not demos:
        raise ValueError("behaviour cloning needs at least one successful expert episode")
    opt = torch.optim.Adam(net.parameters(), lr=lr, eps=1e-5)
    rng = np.random.default_rng(seed)
    # similar slot counts and lengths together (less padding)
    order = np.lexsort(([d.velocities.shape[0] for d in demos], [used_slots(d) for d in demos]))
    batches = [order[i:i + batch_episodes] for i in range(0, len(order), batch_episodes)]
    t0 = time.perf_counter()
    loss_value = float("nan")
    for epoch in range(int(epochs)):
        total, count = 0.0, 0.0
        for bi in rng.permutation(len(batches)):
            inputs, target, valid = pad_batch([demos[i] for i in batches[bi]])
            T, B = valid.shape
            starts = torch.zeros(T, B)
            starts[0] = 1.0
            feats, _ = net.evaluate_sequence(inputs, net.initial_state(B), starts)
            err = ((net.mode(feats) - target) ** 2).sum(-1)
            loss = (err * valid).sum() / valid.sum()
            opt.zero_grad()
            loss.backward()
            torch.nn.utils.clip_grad_norm_(net.parameters(), 1.0)
            opt.step()
            total += loss.item() * float(valid.sum())
            count += float(valid.sum())
        loss_value = total / count
        if log is not None:
            log({"stage": "bc", "epoch": epoch + 1, "bc_loss": loss_value, "seconds": time.perf_counter() - t0})
    return {"bc_loss": loss_value}
