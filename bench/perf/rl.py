"""The recurrent PPO networks (DS-RNN, HEIGHT, NaviSTAR): size, rollout forward and PPO update time."""

from __future__ import annotations

import statistics
import time

import numpy as np
import torch

from bench.perf.common import print_table


def bench_rl(num_envs: int = 16, rollout_steps: int = 30, repeats: int = 3, forwards: int = 50) -> None:
    """Per network (one torch thread): parameters, the median forward of one rollout step for ``num_envs``
    environments, and the median PPO update (DS-RNN's 5 epochs x 2 recurrent mini-batches) over a
    ``num_envs x rollout_steps`` rollout of random actions on training crowds."""
    from baselines.crowdnav_rl.crowds import TrainingCrowds, dsrnn_reward
    from baselines.crowdnav_rl.features import ObservationEncoder
    from baselines.crowdnav_rl.networks import NETWORKS, build_network, parameter_count
    from baselines.crowdnav_rl.policy import to_tensors
    from baselines.crowdnav_rl.ppo import PPOConfig, Rollout, ppo_update

    torch.set_num_threads(1)
    rows = []
    for name in NETWORKS:
        torch.manual_seed(0)
        net = build_network(name)
        enc = ObservationEncoder(net.input_kind)
        crowds = TrainingCrowds(num_envs, 300_000, dsrnn_reward())
        keys = list(range(num_envs))
        for k in keys:
            enc.begin(k)
        state = net.initial_state(num_envs)
        steps, fwd = [], []
        for t in range(max(rollout_steps, forwards)):
            x = to_tensors(enc.encode(crowds.observations(), keys))
            t0 = time.perf_counter()
            with torch.no_grad():
                feats, value, state_next = net.step(x, state)
                action = net.distribution(feats).sample()
                lp, _ = net.log_prob_entropy(feats, action)
            fwd.append(time.perf_counter() - t0)
            if t < rollout_steps:
                steps.append((x, action, lp, value))
            state = state_next
            crowds.step(action.numpy())
        T = rollout_steps
        rollout = Rollout(inputs={k: torch.stack([s[0][k] for s in steps]) for k in steps[0][0]},
                          actions=torch.stack([s[1] for s in steps]), log_probs=torch.stack([s[2] for s in steps]),
                          values=torch.stack([s[3] for s in steps]), rewards=torch.zeros(T, num_envs),
                          dones=torch.zeros(T, num_envs), episode_start=torch.zeros(T, num_envs),
                          last_value=torch.zeros(num_envs), initial_state=net.initial_state(num_envs))
        opt = torch.optim.Adam(net.parameters(), lr=1e-5)
        upd = []
        for r in range(repeats):
            t0 = time.perf_counter()
            ppo_update(net, opt, rollout, PPOConfig(), np.random.default_rng(r))
            upd.append(time.perf_counter() - t0)
        rows.append([name, parameter_count(net), 1e3 * statistics.median(fwd), statistics.median(upd)])
    print_table(f"Recurrent PPO networks ({num_envs} environments, {rollout_steps}-step rollouts, 1 thread)",
                ["network", "parameters", "rollout forward ms", "PPO update s"], rows)
