"""HEIGHT (Liu et al., "HEIGHT: heterogeneous interaction graph transformer for robot navigation in
crowded and constrained environments"), as in its released ``selfAttn_merge_srnn_lidar`` network.

* robot node (the robot's position, goal and heading, with its velocity appended) -> Linear 64 + ReLU;
* human-human self-attention: each pedestrian's relative position and velocity in the robot frame
  (4) -> Linear 128 + ReLU -> q / k / v Linear 128 -> 8-head attention with the padding masked ->
  Linear 64 + ReLU;
* robot-human attention (one head): Linear 64 -> 128 on the robot and on each pedestrian, dot-product
  scores times ``N / sqrt(128)``, softmax over the real pedestrians, weighted sum of the 64-D
  pedestrian embeddings;
* obstacles (only with ``lidar_beams > 0``, for scenes with walls): the obstacle-only lidar scan through
  Conv1d 1->16 (k 10, s 2), 16->32, 32->32, 32->32 (k 5, s 2), ReLU each, flattened -> Linear 64 + ReLU;
* node GRU 128 over [Linear 64->32 (robot), Linear 64->32 (robot-human output), Linear 64->64 (lidar)]
  (ReLU each); actor and critic 128 -> 256 -> 256 Tanh MLPs, critic head 256 -> 1.

HEIGHT acts with a categorical head over nine velocity increments; here the head is the diagonal
Gaussian over the holonomic velocity, as the paper's Table I trains all three recurrent baselines
holonomically (``discrete=True`` with ``action_dim=n`` gives the categorical head).
"""

from __future__ import annotations

import math

import torch
from torch import nn

from baselines.crowdnav_rl.recurrent import (RecurrentActorCritic, init_gru, init_linear, masked_softmax,
                                             tanh_mlp)

ROBOT_DIM = 7  # px, py, gx, gy, theta, vx, vy


def lidar_encoder_output(beams: int) -> int:
    """Flattened size of the 1-D CNN's output for ``beams`` lidar rays."""
    n = beams
    for k in (10, 5, 5, 5):
        n = (n - k) // 2 + 1
    if n < 1:
        raise ValueError(f"lidar_beams = {beams}; allowed: 0 (no lidar) or at least 52 beams")
    return 32 * n


class HEIGHT(RecurrentActorCritic):
    """HEIGHT actor-critic (module docstring)."""

    input_kind = "height"

    def __init__(self, slots: int = 10, embed: int = 64, human_embed: int = 128, heads: int = 8,
                 attention_dim: int = 128, node_hidden: int = 128, mlp_hidden: int = 256, lidar_beams: int = 0,
                 discrete: bool = False, action_dim: int = 2, init_log_std: float = 0.0):
        super().__init__(mlp_hidden, action_dim=action_dim, discrete=discrete, init_log_std=init_log_std)
        self.slots = int(slots)
        self.node_hidden = int(node_hidden)
        self.attention_dim = int(attention_dim)
        self.lidar_beams = int(lidar_beams)
        self.robot_embed = init_linear(nn.Linear(ROBOT_DIM, embed))
        self.human_embed = init_linear(nn.Linear(4, human_embed))
        self.q = init_linear(nn.Linear(human_embed, human_embed))
        self.k = init_linear(nn.Linear(human_embed, human_embed))
        self.v = init_linear(nn.Linear(human_embed, human_embed))
        self.self_attention = nn.MultiheadAttention(human_embed, heads, batch_first=True)
        self.human_out = init_linear(nn.Linear(human_embed, embed))
        self.rh_robot = init_linear(nn.Linear(embed, attention_dim))
        self.rh_human = init_linear(nn.Linear(embed, attention_dim))
        self.robot_in = init_linear(nn.Linear(embed, 32))
        self.crowd_in = init_linear(nn.Linear(embed, 32))
        gru_in = 64
        if self.lidar_beams:
            self.lidar_cnn = nn.Sequential(
                nn.Conv1d(1, 16, 10, stride=2), nn.ReLU(), nn.Conv1d(16, 32, 5, stride=2), nn.ReLU(),
                nn.Conv1d(32, 32, 5, stride=2), nn.ReLU(), nn.Conv1d(32, 32, 5, stride=2), nn.ReLU(), nn.Flatten())
            self.lidar_fc = init_linear(nn.Linear(lidar_encoder_output(self.lidar_beams), embed))
            self.lidar_in = init_linear(nn.Linear(embed, 64))
            gru_in += 64
        self.node_rnn = init_gru(nn.GRUCell(gru_in, node_hidden))
        self.actor = tanh_mlp([node_hidden, mlp_hidden, mlp_hidden])
        self.critic = tanh_mlp([node_hidden, mlp_hidden, mlp_hidden])
        self.critic_head = init_linear(nn.Linear(mlp_hidden, 1), gain=1.0)

    def initial_state(self, batch: int):
        return (torch.zeros(batch, self.node_hidden),)

    def critic_parameters(self):
        return list(self.critic.parameters()) + list(self.critic_head.parameters())

    def forward_step(self, inputs: dict, state):
        (h,) = state
        mask = inputs["pedestrian_mask"].float()  # [B, K]
        robot = torch.relu(self.robot_embed(inputs["robot_node"]))  # [B, 64]
        e = torch.relu(self.human_embed(inputs["spatial_edges"]))  # [B, K, 128]
        pad = mask <= 0
        none = pad.all(-1, keepdim=True)  # no pedestrian: attend to slot 0, whose output is masked below
        key_pad = pad & ~(none & (torch.arange(pad.shape[-1]) == 0))
        hh, _ = self.self_attention(self.q(e), self.k(e), self.v(e), key_padding_mask=key_pad, need_weights=False)
        humans = torch.relu(self.human_out(hh)) * mask.unsqueeze(-1)  # [B, K, 64]
        n = mask.sum(-1, keepdim=True).clamp(min=1.0)
        scores = torch.einsum("bkd,bd->bk", self.rh_human(humans), self.rh_robot(robot))
        a = masked_softmax(scores * (n / math.sqrt(self.attention_dim)), mask)
        crowd = torch.einsum("bk,bkd->bd", a, humans)
        parts = [torch.relu(self.robot_in(robot)), torch.relu(self.crowd_in(crowd))]
        if self.lidar_beams:
            scan = inputs["lidar"].unsqueeze(1)
            parts.append(torch.relu(self.lidar_in(torch.relu(self.lidar_fc(self.lidar_cnn(scan))))))
        h = self.node_rnn(torch.cat(parts, dim=-1), h)
        value = self.critic_head(self.critic(h)).squeeze(-1)
        return self.actor(h), value, (h,)
