"""The guided sampler (DDIM or DPM-Solver++ 2M) as one torch module, the names of its inputs and what every
backend's runner is.

A runner is built for one (batch size, variant set) and called with the prepared numpy feeds (the keys of
:data:`INPUTS`); it returns the normalised samples ``[B, N, 2, 32]``.  Every backend imports this module and
no other backend."""

from __future__ import annotations

from contextlib import contextmanager
from typing import Protocol, Sequence

import numpy as np
import torch
from torch import nn

from planners.sogudiff.model.diffusion import SamplerSchedule
from planners.sogudiff.model.guidance import VARIANTS
from planners.sogudiff.model.network import SoGuDiffModel

#: the feeds of one sampler call, in the order of :meth:`SamplerGraph.forward`; the first six are the conditioning
INPUTS = ("start", "goal", "obstacles", "obstacle_mask", "map", "has_map", "style", "coef", "noise")


class Runner(Protocol):
    """One backend's sampler for a fixed (batch size, variant set)."""

    def __call__(self, feeds: dict) -> np.ndarray:
        """Normalised samples ``[B, N, 2, 32]`` of the feeds :data:`INPUTS`."""


class SamplerGraph(nn.Module):
    """The complete guided sampler for fixed (B, N, variants, schedule) as one module.

    ``schedule``: the per-step coefficients (:class:`~planners.sogudiff.model.diffusion.SamplerSchedule`;
    DDIM when its ``c_d`` is zero).
    ``forward(start, goal, obstacles, obstacle_mask, map, has_map, style, coef, noise)`` with normalised
    conditioning ``[B, ...]``, ``style [B, 4]``, ``coef [B, V]`` (guidance coefficients of the chosen
    variants) and ``noise [B*N, 2, 32]``; returns the normalised samples ``[B, N, 2, 32]``.
    """

    def __init__(self, model: SoGuDiffModel, variant_ids: Sequence[int], mode: str, batch: int,
                 num_samples: int, schedule: SamplerSchedule):
        super().__init__()
        self.model = model
        variants = [VARIANTS[mode][i] for i in variant_ids]
        self.b, self.v, self.n = int(batch), len(variants), int(num_samples)
        scene_keep = torch.tensor([v.scene for v in variants], dtype=torch.bool)
        style_keep = torch.tensor([v.style for v in variants], dtype=torch.bool)
        self.register_buffer("scene_keep", scene_keep.repeat(self.b), persistent=False)
        self.register_buffer("style_keep", style_keep.repeat(self.b, 1), persistent=False)
        self.register_buffer("index", torch.arange(self.b).repeat_interleave(self.v), persistent=False)
        self.schedule = schedule
        self.c_x = [float(c) for c in schedule.c_x]
        self.c_eps = [float(c) for c in schedule.c_eps]
        self.c_d = [float(c) for c in schedule.c_d]
        self.alpha = [float(c) for c in schedule.alpha]
        self.sigma = [float(c) for c in schedule.sigma]
        device = next(model.parameters()).device
        with torch.no_grad():
            self.time_terms = [model.unet.time_cache(torch.tensor([int(t)], device=device))
                               for t in schedule.timesteps]

    def forward(self, start, goal, obstacles, obstacle_mask, map, has_map, style, coef, noise):
        b, v, n = self.b, self.v, self.n
        cond = {"start": start, "goal": goal, "obstacles": obstacles, "obstacle_mask": obstacle_mask,
                "map": map, "has_map": has_map}
        kv, bias = self.model.context_cache(cond, style[self.index], self.scene_keep, self.style_keep, self.index)
        coef = coef.reshape(b, v, 1, 1, 1)
        x, d_prev = noise, None
        for k, terms in enumerate(self.time_terms):
            eps = self.model.unet(x, terms, kv, bias, variants=v, group=n)
            eps_hat = (eps.reshape(b, v, n, 2, -1) * coef).sum(1).reshape(b * n, 2, -1)
            x, d_prev = solver_update(x, eps_hat, d_prev, k, self)
        return x.reshape(b, n, 2, -1)


def solver_update(x, eps_hat, d_prev, k: int, graph: "SamplerGraph"):
    """One sampler step ``k`` (:mod:`planners.sogudiff.model.diffusion`): ``(x_{k+1}, d_k)``; ``d_k``, the data
    prediction, is only formed for a multistep schedule (None for DDIM)."""
    x_next = graph.c_x[k] * x + graph.c_eps[k] * eps_hat
    if not graph.schedule.multistep:
        return x_next, None
    d = (x - graph.sigma[k] * eps_hat) / graph.alpha[k]
    if graph.c_d[k] != 0.0:
        x_next = x_next + graph.c_d[k] * (d - d_prev)
    return x_next, d


@contextmanager
def torch_threads(n: int):
    """Run with ``n`` intra-op threads, restoring the previous setting afterwards."""
    old = torch.get_num_threads()
    if n != old:
        torch.set_num_threads(n)
    try:
        yield
    finally:
        if n != old:
            torch.set_num_threads(old)
