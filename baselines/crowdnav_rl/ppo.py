"""A small recurrent PPO (Schulman et al. 2017) for the graph-RNN baselines.

As in pytorch-a2c-ppo-acktr, the code base of DS-RNN and HEIGHT: rollouts of ``T`` steps from ``B``
environments; generalised advantage estimation (GAE, Schulman et al. 2016); advantages normalised
over the rollout; the clipped surrogate objective and the clipped value loss; Adam; the gradient
norm clipped.  Recurrent mini-batches are groups of whole environment columns: every sequence is one
environment's ``T`` consecutive steps, evaluated from the recurrent state stored at its first step,
and the state is zeroed wherever an episode starts inside it, so no mini-batch sequence carries
anything across an episode boundary.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import torch
from torch import nn

from baselines.crowdnav_rl.recurrent import RecurrentActorCritic, State, select_state


def gae(rewards: torch.Tensor, values: torch.Tensor, dones: torch.Tensor, last_value: torch.Tensor,
        gamma: float, lam: float) -> tuple[torch.Tensor, torch.Tensor]:
    """GAE advantages and returns ``[T, B]``.

    ``dones[t]`` is set where the step ``t`` ended its episode (no bootstrap from ``values[t + 1]``,
    which then belongs to the next episode); ``last_value [B]`` is the value after the last step.
    ``delta_t = r_t + gamma (1 - d_t) V_{t+1} - V_t``, ``A_t = delta_t + gamma lam (1 - d_t) A_{t+1}``,
    returns ``A_t + V_t``.
    """
    T = rewards.shape[0]
    adv = torch.zeros_like(rewards)
    nxt_adv = torch.zeros_like(last_value)
    nxt_value = last_value
    for t in range(T - 1, -1, -1):
        live = 1.0 - dones[t].float()
        delta = rewards[t] + gamma * live * nxt_value - values[t]
        nxt_adv = delta + gamma * lam * live * nxt_adv
        adv[t] = nxt_adv
        nxt_value = values[t]
    return adv, adv + values


def clipped_surrogate(log_prob: torch.Tensor, old_log_prob: torch.Tensor, advantages: torch.Tensor,
                      clip: float) -> torch.Tensor:
    """PPO's policy loss ``-mean(min(rho A, clip(rho, 1 - eps, 1 + eps) A))``, ``rho = exp(lp - lp_old)``."""
    ratio = torch.exp(log_prob - old_log_prob)
    return -torch.min(ratio * advantages, ratio.clamp(1.0 - clip, 1.0 + clip) * advantages).mean()


def clipped_value_loss(values: torch.Tensor, old_values: torch.Tensor, returns: torch.Tensor,
                       clip: float) -> torch.Tensor:
    """``0.5 mean(max((V - R)^2, (V_old + clip(V - V_old, -eps, eps) - R)^2))``."""
    clipped = old_values + (values - old_values).clamp(-clip, clip)
    return 0.5 * torch.max((values - returns) ** 2, (clipped - returns) ** 2).mean()


def recurrent_minibatches(num_envs: int, num_minibatches: int, rng: np.random.Generator) -> list[np.ndarray]:
    """A random split of the environment columns into ``num_minibatches`` groups (whole sequences)."""
    if not 1 <= num_minibatches <= num_envs:
        raise ValueError(f"num_minibatches = {num_minibatches}; allowed: 1..{num_envs} (the environments)")
    return [np.sort(part) for part in np.array_split(rng.permutation(num_envs), num_minibatches)]


@dataclass
class Rollout:
    """One rollout segment: ``inputs[k] [T, B, ...]``, ``actions [T, B, ...]``, ``log_probs``, ``values``,
    ``rewards``, ``dones``, ``episode_start`` ``[T, B]``, ``last_value [B]`` and the state at step 0."""

    inputs: dict
    actions: torch.Tensor
    log_probs: torch.Tensor
    values: torch.Tensor
    rewards: torch.Tensor
    dones: torch.Tensor
    episode_start: torch.Tensor
    last_value: torch.Tensor
    initial_state: State


@dataclass(frozen=True)
class PPOConfig:
    """DS-RNN's PPO settings by default (5 epochs, 2 mini-batches, clip 0.2, value 0.5, entropy 0)."""

    gamma: float = 0.99
    lam: float = 0.95
    clip: float = 0.2
    epochs: int = 5
    minibatches: int = 2
    value_coef: float = 0.5
    entropy_coef: float = 0.0
    max_grad_norm: float = 0.5


def ppo_update(net: RecurrentActorCritic, optimizer: torch.optim.Optimizer, rollout: Rollout, cfg: PPOConfig,
               rng: np.random.Generator, params: list[nn.Parameter] | None = None, critic_only: bool = False
               ) -> dict:
    """``cfg.epochs`` passes of recurrent mini-batches over ``rollout``; returns mean losses.

    ``critic_only`` (the critic warm-up) optimises the value loss alone; ``params`` are the parameters
    clipped and stepped (all of ``net`` by default)."""
    params = list(net.parameters()) if params is None else params
    adv, returns = gae(rollout.rewards, rollout.values, rollout.dones, rollout.last_value, cfg.gamma, cfg.lam)
    adv = (adv - adv.mean()) / (adv.std() + 1e-5)
    B = rollout.rewards.shape[1]
    stats = {"policy_loss": [], "value_loss": [], "entropy": [], "approx_kl": [], "clip_fraction": []}
    for _ in range(cfg.epochs):
        for idx in recurrent_minibatches(B, cfg.minibatches, rng):
            ix = torch.from_numpy(idx)
            inputs = {k: v[:, ix] for k, v in rollout.inputs.items()}
            feats, values = net.evaluate_sequence(inputs, select_state(rollout.initial_state, ix),
                                                  rollout.episode_start[:, ix])
            log_prob, entropy = net.log_prob_entropy(feats, rollout.actions[:, ix])
            old_lp = rollout.log_probs[:, ix]
            p_loss = clipped_surrogate(log_prob, old_lp, adv[:, ix], cfg.clip)
            v_loss = clipped_value_loss(values, rollout.values[:, ix], returns[:, ix], cfg.clip)
            ent = entropy.mean()
            if critic_only:
                loss = cfg.value_coef * v_loss
            else:
                loss = p_loss + cfg.value_coef * v_loss - cfg.entropy_coef * ent
            optimizer.zero_grad()
            loss.backward()
            nn.utils.clip_grad_norm_(params, cfg.max_grad_norm)
            optimizer.step()
            with torch.no_grad():
                log_ratio = log_prob - old_lp
                stats["approx_kl"].append(float(((log_ratio.exp() - 1) - log_ratio).mean()))
                stats["clip_fraction"].append(float(((log_ratio.exp() - 1).abs() > cfg.clip).float().mean()))
            stats["policy_loss"].append(p_loss.item())
            stats["value_loss"].append(v_loss.item())
            stats["entropy"].append(ent.item())
    return {k: float(np.mean(v)) for k, v in stats.items()}
