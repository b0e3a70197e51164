"""Batched bfloat16 runtime of the guided DDIM sampler (paper Sec. IV-B, eq. (2)) for ``act_batch``.

On CPU the float32 sampler is compute-bound already for one scene (``runtime.py``, "Compute budget":
~1.7 GFLOP per guided sample, ~50 GFLOP/s on one core), so planning for many episodes at once does
not make an episode-step cheaper.  CPUs with AMX or AVX512-BF16 multiply bfloat16 matrices about ten
times faster than float32; this runtime uses that for large batches:

* the conditioning (token encoder, cross-attention K/V) runs once per call in float32, eager torch;
* ONE denoising step -- the U-Net in bfloat16, the CFG combination of eq. (2) and the DDIM update in
  float32 -- is compiled by ``torch.compile`` (inductor, with its ``freezing`` option: fused
  elementwise C++ loops, oneDNN matrix products), with the step's modulation terms and DDIM
  coefficients as inputs, so the same compiled graph serves all 20 steps;
* shapes are static: a batch of ``B`` scenes is padded to the next power of two (repeating the last
  scene, whose extra rows are dropped), so a job compiles at most a handful of graphs (~20 s each, once
  per process; inductor caches them on disk for later processes).

The samples differ from the float32 runtimes by bfloat16 rounding (8 mantissa bits; measured on the
shipped checkpoint in ``tests/test_runtime_bf16.py``).  Needs a C++ compiler (inductor); checked
when the runner is built.
"""

from __future__ import annotations

import copy
import os
import shutil
from typing import Sequence

import numpy as np
import torch

from planners.sogudiff.runtime.graph import INPUTS, torch_threads

MIN_BATCH = 4  # smaller batches run on the single-scene runtime (compiling for them does not pay)


def padded_batch(b: int) -> int:
    """The static batch size a batch of ``b`` scenes runs at: the next power of two >= b."""
    if b < 1:
        raise ValueError(f"batch = {b!r}; must be >= 1")
    return 1 << (int(b) - 1).bit_length()


def check_compiler() -> str:
    """The C++ compiler inductor will use; a clear error when there is none."""
    for name in (os.environ.get("CXX"), "g++", "c++", "clang++"):
        if name and shutil.which(name):
            return shutil.which(name)
    raise RuntimeError("backend='bf16' compiles the sampler with torch.compile (inductor), which needs a C++ "
                       "compiler (g++, c++ or clang++, or $CXX); none was found on PATH. Use backend='fused'.")


def cpu_has_fast_bf16() -> bool:
    """True when the CPU multiplies bfloat16 natively (AMX-BF16 or AVX512-BF16); elsewhere the bf16 runtime
    works but is slower than float32."""
    try:
        with open("/proc/cpuinfo") as f:
            flags = f.read()
    except OSError:
        return False
    return "amx_bf16" in flags or "avx512_bf16" in flags


def _cast(t, dtype):
    if torch.is_tensor(t):
        return t.to(dtype) if t.is_floating_point() else t
    if isinstance(t, (list, tuple)):
        return type(t)(_cast(x, dtype) for x in t)
    return t


def _pad(a: np.ndarray, rows: int) -> np.ndarray:
    """``a`` with its last row repeated up to ``rows`` rows."""
    if a.shape[0] == rows:
        return a
    return np.concatenate([a, np.repeat(a[-1:], rows - a.shape[0], axis=0)])


class _Denoise(torch.nn.Module):
    """One DDIM step with per-axis CFG for ``b`` scenes x ``v`` variants x ``n`` candidates."""

    def __init__(self, unet, b: int, v: int, n: int):
        super().__init__()
        self.unet, self.b, self.v, self.n = unet, b, v, n

    def forward(self, x, terms, c_x, c_eps, kv, bias, coef):
        b, v, n = self.b, self.v, self.n
        eps = self.unet(x.to(torch.bfloat16), terms, kv, bias, variants=v, group=n).float()
        eps_hat = (eps.reshape(b, v, n, 2, -1) * coef.reshape(b, v, 1, 1, 1)).sum(1).reshape(b * n, 2, -1)
        return c_x * x + c_eps * eps_hat


class BF16Runner:
    """The sampler of :class:`~planners.sogudiff.runtime.graph.SamplerGraph` ``graph`` (built for the padded
    batch) in bfloat16 with one compiled denoising step; ``__call__(feeds)`` takes the feeds of the real
    batch and returns ``[B, N, 2, 32]`` like the other runners."""

    def __init__(self, graph, threads: int):
        check_compiler()
        self._threads = torch_threads
        self.graph, self.threads = graph, int(threads)
        unet = copy.deepcopy(graph.model.unet).to(torch.bfloat16).eval()
        # inductor's freezing option: measured ~10 % faster here; a second model in the same process still
        # gets its own weights (tests/test_runtime_bf16.py)
        self.step = torch.compile(_Denoise(unet, graph.b, graph.v, graph.n), dynamic=False,
                                  options={"freezing": True})
        self.terms = [_cast(t, torch.bfloat16) for t in graph.time_terms]
        self.c_x = [torch.tensor(c, dtype=torch.float32) for c in graph.c_x]
        self.c_eps = [torch.tensor(c, dtype=torch.float32) for c in graph.c_eps]

    def __call__(self, feeds: dict) -> np.ndarray:
        g = self.graph
        b = feeds["start"].shape[0]
        rows = {k: _pad(feeds[k], g.b if k != "noise" else g.b * g.n) for k in INPUTS}
        with self._threads(self.threads), torch.inference_mode():
            t = {k: torch.from_numpy(np.ascontiguousarray(rows[k])) for k in INPUTS}
            cond = {k: t[k] for k in INPUTS[:6]}
            kv, bias = g.model.context_cache(cond, t["style"][g.index], g.scene_keep, g.style_keep, g.index)
            kv, bias = _cast(kv, torch.bfloat16), _cast(bias, torch.bfloat16)
            x = t["noise"]
            for terms, c_x, c_eps in zip(self.terms, self.c_x, self.c_eps):
                x = self.step(x, terms, c_x, c_eps, kv, bias, t["coef"])
        return x.reshape(g.b, g.n, 2, -1)[:b].numpy()


__all__: Sequence[str] = ("BF16Runner", "MIN_BATCH", "check_compiler", "cpu_has_fast_bf16", "padded_batch")
