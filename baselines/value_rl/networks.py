"""The value networks of CADRL, LSTM-RL, SARL and RGL.

Every network maps a batch of rotated joint states (:mod:`.state`) to one value per
state: ``forward(self_state [B, 6], pairs [B, N, 13], mask [B, N]) -> [B]``.  The mask
marks real pedestrians (CrowdNav always has five; here 1-10 are observed, padded to N),
and every network is invariant to what the padded rows hold.  ReLU between layers, none
after the last unless stated.

* CADRL: one MLP 13 -> 150 -> 100 -> 100 -> 1 per (robot, pedestrian) pair; with several
  pedestrians the value is the minimum over the pairs.
* LSTM-RL: pairs sorted by decreasing distance (the closest fed last) through an LSTM
  (hidden 50); [robot 6, final hidden 50] -> 150 -> 100 -> 100 -> 1.
* SARL: e_i = MLP1(pair) 13 -> 150 -> 100 (ReLU after the last); h_i = MLP2(e_i)
  100 -> 100 -> 50; attention score MLP([e_i, mean_j e_j]) 200 -> 100 -> 100 -> 1, softmax
  over the real pedestrians; crowd feature sum_i a_i h_i; value MLP3([robot 6, crowd 50])
  150 -> 100 -> 100 -> 1.
* RGL (the relational graph of RGL's ``mp_linear`` variant, pedestrians propagated at constant
  velocity): robot node MLP 6 -> 64 -> 32, pedestrian nodes MLP 7 -> 64 -> 32 (ReLU after the
  last); embedded-Gaussian similarity ``A = softmax_row(X W_a X^T)`` over the real nodes; two
  graph convolutions ``H' = ReLU(A H W_l) + H``; value MLP on the robot node 32 -> 32 -> 100 ->
  100 -> 1.  Unlike the original, whose nodes are the raw world-frame states (robot 9-D,
  pedestrian 5-D; its scenes always start at (0, -4)), the nodes here are the goal-frame robot
  part and pedestrian part of the rotated state: our scenes start anywhere in a 15 m square.
"""

from __future__ import annotations

import torch
from torch import nn
from torch.nn.utils.rnn import pack_padded_sequence

from baselines.value_rl.state import DIST_INDEX, PAIR_DIM, SELF_DIM

MODELS = ("cadrl", "lstm_rl", "sarl", "rgl")


def mlp(dims: list[int], last_relu: bool = False) -> nn.Sequential:
    layers: list[nn.Module] = []
    for i in range(len(dims) - 1):
        layers.append(nn.Linear(dims[i], dims[i + 1]))
        if i < len(dims) - 2 or last_relu:
            layers.append(nn.ReLU())
    return nn.Sequential(*layers)


class CADRLValue(nn.Module):
    """CADRL: pairwise value network, minimum over the pedestrians."""

    def __init__(self, dims=(150, 100, 100)):
        super().__init__()
        self.net = mlp([PAIR_DIM, *dims, 1])

    def forward(self, self_state: torch.Tensor, pairs: torch.Tensor, mask: torch.Tensor) -> torch.Tensor:
        v = self.net(pairs).squeeze(-1)  # [B, N]
        return v.masked_fill(~mask, float("inf")).min(dim=1).values


class LSTMRLValue(nn.Module):
    """LSTM-RL: an LSTM over the pairs from the farthest to the closest pedestrian."""

    def __init__(self, hidden: int = 50, dims=(150, 100, 100)):
        super().__init__()
        self.lstm = nn.LSTM(PAIR_DIM, hidden, batch_first=True)
        self.mlp = mlp([SELF_DIM + hidden, *dims, 1])

    def forward(self, self_state: torch.Tensor, pairs: torch.Tensor, mask: torch.Tensor) -> torch.Tensor:
        # real pedestrians first, by decreasing distance; padding after them (excluded by packing)
        key = torch.where(mask, pairs[..., DIST_INDEX], torch.full_like(pairs[..., DIST_INDEX], -1.0))
        order = torch.argsort(key, dim=1, descending=True)
        seq = torch.gather(pairs, 1, order[..., None].expand_as(pairs))
        lengths = mask.sum(dim=1).clamp(min=1).cpu()
        packed = pack_padded_sequence(seq, lengths, batch_first=True, enforce_sorted=False)
        _, (h, _) = self.lstm(packed)
        return self.mlp(torch.cat([self_state, h[-1]], dim=1)).squeeze(-1)


class SARLValue(nn.Module):
    """SARL: pairwise embeddings pooled by self-attention."""

    def __init__(self):
        super().__init__()
        self.mlp1 = mlp([PAIR_DIM, 150, 100], last_relu=True)
        self.mlp2 = mlp([100, 100, 50])
        self.attention = mlp([200, 100, 100, 1])
        self.mlp3 = mlp([SELF_DIM + 50, 150, 100, 100, 1])

    def attention_weights(self, pairs: torch.Tensor, mask: torch.Tensor) -> torch.Tensor:
        e = self.mlp1(pairs)  # [B, N, 100]
        return self._weights(e, mask)

    def _weights(self, e: torch.Tensor, mask: torch.Tensor) -> torch.Tensor:
        m = mask.to(e.dtype)[..., None]
        mean = (e * m).sum(dim=1, keepdim=True) / m.sum(dim=1, keepdim=True).clamp(min=1.0)
        score = self.attention(torch.cat([e, mean.expand_as(e)], dim=2)).squeeze(-1)
        return torch.softmax(score.masked_fill(~mask, float("-inf")), dim=1)

    def forward(self, self_state: torch.Tensor, pairs: torch.Tensor, mask: torch.Tensor) -> torch.Tensor:
        e = self.mlp1(pairs)
        a = self._weights(e, mask)
        crowd = (a[..., None] * self.mlp2(e)).sum(dim=1)
        return self.mlp3(torch.cat([self_state, crowd], dim=1)).squeeze(-1)


class RGLValue(nn.Module):
    """RGL: a relational graph over the robot and the pedestrians, two graph convolutions."""

    def __init__(self, width: int = 32, layers: int = 2):
        super().__init__()
        self.robot_embed = mlp([SELF_DIM, 64, width], last_relu=True)
        self.human_embed = mlp([PAIR_DIM - SELF_DIM, 64, width], last_relu=True)
        self.w_a = nn.Parameter(torch.randn(width, width) * (1.0 / width ** 0.5))
        self.convs = nn.ModuleList(nn.Linear(width, width, bias=False) for _ in range(layers))
        self.value = mlp([width, 32, 100, 100, 1])

    def forward(self, self_state: torch.Tensor, pairs: torch.Tensor, mask: torch.Tensor) -> torch.Tensor:
        x = torch.cat([self.robot_embed(self_state)[:, None, :], self.human_embed(pairs[..., SELF_DIM:])], dim=1)
        nodes = torch.cat([torch.ones_like(mask[:, :1]), mask], dim=1)  # the robot node is always real
        sim = x @ self.w_a @ x.transpose(1, 2)
        a = torch.softmax(sim.masked_fill(~nodes[:, None, :], float("-inf")), dim=2)
        h = x
        for conv in self.convs:
            h = torch.relu(a @ conv(h)) + h
        return self.value(h[:, 0]).squeeze(-1)


def build_value_network(model: str) -> nn.Module:
    """The value network called ``model`` (one of :data:`MODELS`)."""
    nets = {"cadrl": CADRLValue, "lstm_rl": LSTMRLValue, "sarl": SARLValue, "rgl": RGLValue}
    if model not in nets:
        raise ValueError(f"model = {model!r}; allowed: {list(MODELS)}")
    return nets[model]()
