"""DS-RNN (Liu et al. 2021, "Decentralized structural-RNN for robot crowd navigation with deep RL").

The robot-centred spatio-temporal graph of the paper, as in its released network:

* temporal edge RNN: robot velocity (2) -> Linear 64 + ReLU -> GRU 256;
* spatial edge RNN: one GRU shared by all robot-pedestrian edges, one hidden state per edge:
  relative position (2) -> Linear 64 + ReLU -> GRU 256;
* edge attention (robot-centred, one head): ``q = W_t h_temporal``, ``k_i = W_s h_spatial_i`` (256 -> 64),
  score ``k_i . q`` times the temperature ``N / sqrt(64)`` (N real pedestrians), softmax over the real
  pedestrians, attention output ``sum_i a_i h_spatial_i`` (256);
* node RNN: robot node (7) -> Linear 3 -> Linear 64 + ReLU; edges [h_temporal, attention] (512) ->
  Linear 64 + ReLU; GRU 128 over both (128) -> Linear 256;
* actor and critic: separate 256 -> 256 -> 256 Tanh MLPs, critic head 256 -> 1, diagonal Gaussian
  actions (the holonomic velocity) with a learnable state-independent log-std.

Up to ``slots`` pedestrians (here 1-10): padded slots are masked out of the attention and their edge
states are held at zero, so nothing a padded slot holds reaches the output.
"""

from __future__ import annotations

import math

import torch
from torch import nn

from baselines.crowdnav_rl.recurrent import (RecurrentActorCritic, init_gru, init_linear, masked_softmax,
                                             tanh_mlp)

ROBOT_NODE_DIM = 7  # px, py, radius, gx, gy, v_pref, theta


class DSRNN(RecurrentActorCritic):
    """DS-RNN actor-critic (module docstring)."""

    input_kind = "dsrnn"

    def __init__(self, slots: int = 10, edge_embed: int = 64, edge_hidden: int = 256, attention_dim: int = 64,
                 node_embed: int = 64, node_hidden: int = 128, output_dim: int = 256, mlp_hidden: int = 256,
                 init_log_std: float = 0.0):
        super().__init__(mlp_hidden, action_dim=2, init_log_std=init_log_std)
        self.slots = int(slots)
        self.edge_hidden = int(edge_hidden)
        self.node_hidden = int(node_hidden)
        self.attention_dim = int(attention_dim)
        self.temporal_embed = init_linear(nn.Linear(2, edge_embed))
        self.temporal_rnn = init_gru(nn.GRUCell(edge_embed, edge_hidden))
        self.spatial_embed = init_linear(nn.Linear(2, edge_embed))
        self.spatial_rnn = init_gru(nn.GRUCell(edge_embed, edge_hidden))
        self.attention_temporal = init_linear(nn.Linear(edge_hidden, attention_dim))
        self.attention_spatial = init_linear(nn.Linear(edge_hidden, attention_dim))
        self.robot_reduce = init_linear(nn.Linear(ROBOT_NODE_DIM, 3))
        self.robot_embed = init_linear(nn.Linear(3, node_embed))
        self.edges_embed = init_linear(nn.Linear(2 * edge_hidden, node_embed))
        self.node_rnn = init_gru(nn.GRUCell(2 * node_embed, node_hidden))
        self.node_output = init_linear(nn.Linear(node_hidden, output_dim))
        self.actor = tanh_mlp([output_dim, mlp_hidden, mlp_hidden])
        self.critic = tanh_mlp([output_dim, mlp_hidden, mlp_hidden])
        self.critic_head = init_linear(nn.Linear(mlp_hidden, 1), gain=1.0)

    def initial_state(self, batch: int):
        return (torch.zeros(batch, self.edge_hidden), torch.zeros(batch, self.slots, self.edge_hidden),
                torch.zeros(batch, self.node_hidden))

    def critic_parameters(self):
        return list(self.critic.parameters()) + list(self.critic_head.parameters())

    def edge_attention(self, h_temporal: torch.Tensor, h_spatial: torch.Tensor, mask: torch.Tensor) -> torch.Tensor:
        """DS-RNN's edge attention: weights ``[B, K]`` over the real pedestrians."""
        q = self.attention_temporal(h_temporal)  # [B, d]
        k = self.attention_spatial(h_spatial)  # [B, K, d]
        n = mask.sum(-1, keepdim=True).clamp(min=1.0)
        scores = torch.einsum("bkd,bd->bk", k, q) * (n / math.sqrt(self.attention_dim))
        return masked_softmax(scores, mask)

    def forward_step(self, inputs: dict, state):
        h_t, h_s, h_n = state
        mask = inputs["pedestrian_mask"].float()  # [B, K]
        B, K = mask.shape
        h_s = h_s[:, :K]  # a state with more slots than the inputs (all empty) is cut to the inputs' slots
        h_t = self.temporal_rnn(torch.relu(self.temporal_embed(inputs["temporal_edge"])), h_t)
        # the shared spatial edge GRU runs on the real edges only; a padded slot holds no state
        real = mask.reshape(-1) > 0
        e_s = torch.relu(self.spatial_embed(inputs["spatial_edges"].reshape(B * K, -1)[real]))
        h_real = self.spatial_rnn(e_s, h_s.reshape(B * K, -1)[real])
        h_s = torch.zeros(B * K, self.edge_hidden, dtype=h_real.dtype).index_put((real,), h_real).reshape(B, K, -1)
        a = self.edge_attention(h_t, h_s, mask)
        attended = torch.einsum("bk,bkh->bh", a, h_s)
        robot = torch.relu(self.robot_embed(self.robot_reduce(inputs["robot_node"])))
        edges = torch.relu(self.edges_embed(torch.cat([h_t, attended], dim=-1)))
        h_n = self.node_rnn(torch.cat([robot, edges], dim=-1), h_n)
        x = self.node_output(h_n)
        value = self.critic_head(self.critic(x)).squeeze(-1)
        return self.actor(x), value, (h_t, h_s, h_n)
