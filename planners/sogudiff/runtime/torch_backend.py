"""The ``torch`` backend: the sampler graph in eager mode (any config, any device)."""

from __future__ import annotations

import numpy as np
import torch

from planners.sogudiff.runtime.graph import INPUTS, SamplerGraph, torch_threads


class TorchRunner:
    def __init__(self, graph: SamplerGraph, threads: int, device):
        self.graph, self.threads, self.device = graph.to(device), threads, device

    def __call__(self, feeds: dict) -> np.ndarray:
        with torch_threads(self.threads), torch.inference_mode():
            args = [torch.from_numpy(feeds[k]).to(self.device) for k in INPUTS]
            return self.graph(*args).cpu().numpy()
