"""NaviSTAR (Wang et al. 2023, "NaviSTAR: socially aware robot navigation with hybrid spatio-temporal
graph transformer and preference learning"), its STAR network sized for a CPU and trained by PPO.

One step, with every agent a token ``[x, y, type]`` relative to the robot (robot, pedestrians, goal):

1. spatial graph block: tokens -> Linear ``d``; a transformer encoder layer over the tokens and a
   two-layer GCN whose adjacency is the pairwise Euclidean distance matrix of the tokens plus the
   identity, row-normalised; the two fused by a learned sigmoid gate;
2. temporal transformer per agent: the agent's current spatial feature attends (causally) to its own
   features of the last ``window`` steps of the episode (the recurrent state holds them);
3. cross-attention (one head): the robot's spatial feature queries the agents' temporal features
   (the visible ones), concatenated with the query and projected to ``d``;
4. fusion with the robot-node embedding (7 -> 3 -> ``d``) in a second causal temporal transformer
   over ``2 d`` features (same window) -> Linear ``d`` -> actor ``d -> actor_hidden`` Tanh and critic heads.

Differences from the released model (hidden 128, FFN 1024, 3 layers, 8 heads, dropout 0.1, SAC): hidden
``d = 64``, FFN 256, one layer per block, 4 heads, no dropout (it would make PPO's probability ratios
noisy), trained with the same PPO as DS-RNN; its temporal window is carried step by step as recurrent
state instead of re-running the transformer over the rollout.  Padded pedestrians are masked out of
every attention and of the GCN.
"""

from __future__ import annotations

import torch
from torch import nn

from baselines.crowdnav_rl.recurrent import RecurrentActorCritic, init_linear, masked_softmax, tanh_mlp

ROBOT_NODE_DIM = 7


class AttentionBlock(nn.Module):
    """Post-norm transformer layer: multi-head attention of ``query`` over ``keys`` and a ReLU FFN."""

    def __init__(self, d: int, heads: int, ffn: int):
        super().__init__()
        self.attention = nn.MultiheadAttention(d, heads, batch_first=True)
        self.norm1 = nn.LayerNorm(d)
        self.ffn = nn.Sequential(nn.Linear(d, ffn), nn.ReLU(), nn.Linear(ffn, d))
        self.norm2 = nn.LayerNorm(d)

    def forward(self, query: torch.Tensor, keys: torch.Tensor, key_pad: torch.Tensor) -> torch.Tensor:
        a, _ = self.attention(query, keys, keys, key_padding_mask=key_pad, need_weights=False)
        x = self.norm1(query + a)
        return self.norm2(x + self.ffn(x))


def safe_key_pad(valid: torch.Tensor) -> torch.Tensor:
    """``key_padding_mask`` (True = ignore) from ``valid``; a row with nothing valid keeps key 0 so that
    attention stays finite (that row's output is masked by its caller)."""
    pad = ~valid
    none = pad.all(-1, keepdim=True)
    first = torch.zeros_like(pad)
    first[..., 0] = True
    return pad & ~(none & first)


class NaviSTAR(RecurrentActorCritic):
    """The STAR actor-critic (module docstring)."""

    input_kind = "navistar"

    def __init__(self, slots: int = 10, d: int = 64, ffn: int = 256, heads: int = 4, window: int = 5,
                 actor_hidden: int = 256, init_log_std: float = 0.0):
        super().__init__(actor_hidden, action_dim=2, init_log_std=init_log_std)
        self.tokens = int(slots) + 2
        self.d = int(d)
        self.window = int(window)
        self.embed = init_linear(nn.Linear(4, d))
        self.spatial = AttentionBlock(d, heads, ffn)
        self.gcn = nn.ModuleList([init_linear(nn.Linear(d, d)), init_linear(nn.Linear(d, d))])
        self.gate = init_linear(nn.Linear(2 * d, d), gain=1.0)
        self.temporal = AttentionBlock(d, heads, ffn)
        self.time_embed = nn.Parameter(torch.zeros(window + 1, d))
        self.cross_q = init_linear(nn.Linear(d, d), gain=1.0)
        self.cross_k = init_linear(nn.Linear(d, d), gain=1.0)
        self.cross_out = init_linear(nn.Linear(2 * d, d))
        self.robot_reduce = init_linear(nn.Linear(ROBOT_NODE_DIM, 3))
        self.robot_embed = init_linear(nn.Linear(3, d))
        self.fusion = AttentionBlock(2 * d, heads, 2 * ffn)
        self.fusion_time = nn.Parameter(torch.zeros(window + 1, 2 * d))
        self.out = init_linear(nn.Linear(2 * d, d))
        self.actor = tanh_mlp([d, actor_hidden])
        self.critic = tanh_mlp([d, actor_hidden])
        self.critic_head = init_linear(nn.Linear(actor_hidden, 1), gain=1.0)

    def initial_state(self, batch: int):
        W, A, d = self.window, self.tokens, self.d
        return (torch.zeros(batch, W, A, d), torch.zeros(batch, W, A), torch.zeros(batch, W, 2 * d),
                torch.zeros(batch, W))

    def critic_parameters(self):
        return list(self.critic.parameters()) + list(self.critic_head.parameters())

    def spatial_block(self, tokens: torch.Tensor, valid: torch.Tensor) -> torch.Tensor:
        """Gated fusion of the spatial transformer and the distance-adjacency GCN, ``[B, A, d]``."""
        x = torch.relu(self.embed(tokens))
        t = self.spatial(x, x, safe_key_pad(valid))
        vf = valid.float()
        adj = torch.cdist(tokens[..., :2], tokens[..., :2]) + torch.eye(tokens.shape[1])
        adj = adj * vf.unsqueeze(1) * vf.unsqueeze(2)
        adj = adj / adj.sum(-1, keepdim=True).clamp(min=1e-9)
        c = x
        for layer in self.gcn:
            c = torch.relu(layer(adj @ c))
        g = torch.sigmoid(self.gate(torch.cat([t, c], dim=-1)))
        return (g * t + (1.0 - g) * c) * vf.unsqueeze(-1)

    def forward_step(self, inputs: dict, state):
        hist, hist_valid, fused_hist, fused_valid = state
        valid = inputs["token_mask"] > 0  # [B, A]
        B, A = valid.shape
        W, d = self.window, self.d
        s = self.spatial_block(inputs["agent_tokens"], valid)  # [B, A, d]
        # per-agent temporal transformer over [its last W features, now]
        seq = torch.cat([hist, s.unsqueeze(1)], dim=1) + self.time_embed.view(1, W + 1, 1, d)  # [B, W+1, A, d]
        seq = seq.permute(0, 2, 1, 3).reshape(B * A, W + 1, d)
        seq_valid = torch.cat([hist_valid > 0, valid.unsqueeze(1)], dim=1).permute(0, 2, 1).reshape(B * A, W + 1)
        temporal = self.temporal(seq[:, -1:], seq, safe_key_pad(seq_valid)).reshape(B, A, d)
        temporal = temporal * valid.float().unsqueeze(-1)
        # the robot's spatial feature queries the visible agents
        q = self.cross_q(s[:, 0])
        w = masked_softmax(torch.einsum("bad,bd->ba", self.cross_k(temporal), q) / d ** 0.5, valid.float())
        cross = torch.relu(self.cross_out(torch.cat([s[:, 0], torch.einsum("ba,bad->bd", w, temporal)], dim=-1)))
        robot = torch.relu(self.robot_embed(self.robot_reduce(inputs["robot_node"])))
        f = torch.cat([cross, robot], dim=-1)  # [B, 2d]
        fseq = torch.cat([fused_hist, f.unsqueeze(1)], dim=1) + self.fusion_time.unsqueeze(0)
        fvalid = torch.cat([fused_valid > 0, torch.ones(B, 1, dtype=torch.bool)], dim=1)
        fused = self.fusion(fseq[:, -1:], fseq, ~fvalid).squeeze(1)
        x = torch.relu(self.out(fused))
        value = self.critic_head(self.critic(x)).squeeze(-1)
        new_state = (torch.cat([hist[:, 1:], s.unsqueeze(1)], dim=1),
                     torch.cat([hist_valid[:, 1:], valid.float().unsqueeze(1)], dim=1),
                     torch.cat([fused_hist[:, 1:], f.unsqueeze(1)], dim=1),
                     torch.cat([fused_valid[:, 1:], torch.ones(B, 1)], dim=1))
        return self.actor(x), value, new_state
