"""The sampler interface of the SoGuDiff planner: :class:`GuidedSampler`, and the registry of its backends.

A backend is a factory ``(graph, sampler, feeds) -> runner`` in :data:`RUNNERS`; its module is
imported here (``bf16``, which needs a C++ compiler, only when it is first used).  The package
docstring (:mod:`planners.sogudiff.runtime`) describes the sampling loop and the backends.
"""

from __future__ import annotations

import threading
from typing import Optional, Union

import numpy as np
import torch

from planners.sogudiff.conditioning import validate_cond
from planners.sogudiff.model.diffusion import SOLVERS, SPACINGS, sampler_schedule
from planners.sogudiff.model.guidance import check_mode, guidance_coefficients, used_variants, validate_styles
from planners.sogudiff.model.checkpoint import SoGuDiffCheckpoint, load_checkpoint
from planners.sogudiff.runtime.fused import FusedRunner, FusedUNet
from planners.sogudiff.runtime.graph import SamplerGraph
from planners.sogudiff.runtime.onnx_backend import OnnxRunner, export_onnx
from planners.sogudiff.runtime.torch_backend import TorchRunner


def _fused(graph: SamplerGraph, sampler: "GuidedSampler", feeds: dict):
    return FusedRunner(graph, sampler.packed, sampler.fused_time_terms, sampler.threads, sampler.scene_threads)


def _torch(graph: SamplerGraph, sampler: "GuidedSampler", feeds: dict):
    return TorchRunner(graph, sampler.threads, sampler.device)


def _onnx(graph: SamplerGraph, sampler: "GuidedSampler", feeds: dict):
    return OnnxRunner(export_onnx(graph, feeds), sampler.threads)


def _bf16(graph: SamplerGraph, sampler: "GuidedSampler", feeds: dict):
    from planners.sogudiff.runtime.bf16 import BF16Runner

    return BF16Runner(graph, sampler.threads)


#: backend name -> factory of its runner (:class:`~planners.sogudiff.runtime.graph.Runner`)
RUNNERS = {"fused": _fused, "torch": _torch, "onnx": _onnx, "bf16": _bf16}
BACKENDS = tuple(RUNNERS)


class GuidedSampler:
    """N guided candidate trajectories per scene (the planner's diffusion stage).

    ``checkpoint``: a path or a loaded :class:`~planners.sogudiff.model.checkpoint.SoGuDiffCheckpoint`.
    ``mode``: ``per_axis`` (eq. (2), 6 variants) or ``joint`` (3 variants); a joint-trained checkpoint
    only supports ``joint``.  ``style_weight``: w (scalar or one per axis, default 5), normalised
    over the active axes when ``normalize_weights``; ``scene_weight``: w_s (default 1).
    ``threads``: intra-op threads of the torch / onnx backends (the fused one is single-threaded).
    ``backend``: ``fused`` (numba, default), ``torch`` (eager), ``onnx`` (onnxruntime) or ``bf16``
    (compiled bfloat16 for batches >= 4, ``fused`` below); ``device`` applies to the torch backend only.
    ``solver`` / ``timestep_spacing``: ``ddim`` / ``leading`` (the paper's sampler, default) or the faster
    ``dpmpp_2m`` (DPM-Solver++ 2M, not on ``bf16``) and the ``matched`` spacing
    (:func:`~planners.sogudiff.model.diffusion.sampler_schedule`); ``ddim_steps`` is the number of steps of either.
    ``scene_threads``: threads over the scenes of a batch in the fused backend (default 1; the samples are
    the same bit for bit at any value).
    """

    def __init__(self, checkpoint: Union[str, "object", SoGuDiffCheckpoint], num_samples: int = 5,
                 ddim_steps: int = 20, mode: str = "per_axis", style_weight=5.0, scene_weight: float = 1.0,
                 normalize_weights: bool = True, threads: int = 2, backend: str = "fused", device: str = "cpu",
                 solver: str = "ddim", timestep_spacing: str = "leading", scene_threads: int = 1):
        if backend not in BACKENDS:
            raise ValueError(f"backend = {backend!r}; allowed: {list(BACKENDS)}")
        if solver not in SOLVERS:
            raise ValueError(f"solver = {solver!r}; allowed: {list(SOLVERS)}")
        if timestep_spacing not in SPACINGS:
            raise ValueError(f"timestep_spacing = {timestep_spacing!r}; allowed: {list(SPACINGS)}")
        if backend == "bf16" and solver != "ddim":
            raise ValueError(f"solver = {solver!r} with backend='bf16'; the bf16 backend runs solver='ddim' only "
                             f"(use backend fused, torch or onnx)")
        if int(num_samples) < 1:
            raise ValueError(f"num_samples = {num_samples!r}; allowed: an integer >= 1")
        if int(threads) < 1:
            raise ValueError(f"threads = {threads!r}; allowed: an integer >= 1")
        if isinstance(scene_threads, bool) or int(scene_threads) != scene_threads or scene_threads < 1:
            raise ValueError(f"scene_threads = {scene_threads!r}; allowed: an integer >= 1 (threads over the scenes "
                             f"of a batch, fused backend)")
        self.scene_threads = int(scene_threads)
        if backend != "torch" and str(device) != "cpu":
            raise ValueError(f"device = {device!r} with backend={backend!r}; only backend='torch' runs on {device!r}")
        self.checkpoint = checkpoint if isinstance(checkpoint, SoGuDiffCheckpoint) else load_checkpoint(checkpoint)
        check_mode(mode, self.checkpoint.cfg_mode, source=f"checkpoint {self.checkpoint.path or '(in memory)'}")
        self.mode, self.backend, self.device = mode, backend, torch.device(device)
        self.num_samples, self.threads = int(num_samples), int(threads)
        self.ddim_steps, self.solver, self.timestep_spacing = int(ddim_steps), solver, timestep_spacing
        self.schedule = sampler_schedule(self.checkpoint.alphas_cumprod, self.ddim_steps, solver, timestep_spacing)
        self.timesteps, self.c_x, self.c_eps = self.schedule.timesteps, self.schedule.c_x, self.schedule.c_eps
        # validate the guidance settings once (raises on bad values)
        guidance_coefficients(mode, np.zeros((1, 4)), scene_weight, style_weight, normalize_weights)
        self.style_weight, self.scene_weight = style_weight, float(scene_weight)
        self.normalize_weights = bool(normalize_weights)
        self.model = self.checkpoint.model
        if backend == "torch":
            self.model = self.model.to(self.device)
        self.model.eval()
        self._runners: dict = {}
        self._lock = threading.Lock()
        if backend == "bf16":
            from planners.sogudiff.runtime.bf16 import check_compiler

            check_compiler()
        self.packed = None
        if backend == "fused" or (backend == "bf16" and not FusedUNet.unsupported(self.model.cfg)):
            self.packed = FusedUNet(self.model)
            self.fused_time_terms = self.packed.time_terms(self.timesteps)

    # -- settings -----------------------------------------------------------------------------------
    def set_weights(self, style_weight=None, scene_weight: Optional[float] = None,
                    normalize_weights: Optional[bool] = None) -> None:
        """Change the guidance weights at runtime (no re-export needed unless w_s moves to/from 1)."""
        sw = self.style_weight if style_weight is None else style_weight
        ss = self.scene_weight if scene_weight is None else float(scene_weight)
        nw = self.normalize_weights if normalize_weights is None else bool(normalize_weights)
        guidance_coefficients(self.mode, np.zeros((1, 4)), ss, sw, nw)
        self.style_weight, self.scene_weight, self.normalize_weights = sw, ss, nw

    def coefficients(self, style: np.ndarray) -> np.ndarray:
        """Guidance coefficients ``[B, V]`` of eq. (2) for validated styles ``[B, 4]``."""
        return guidance_coefficients(self.mode, style, self.scene_weight, self.style_weight, self.normalize_weights)

    # -- sampling -----------------------------------------------------------------------------------
    def _noise(self, batch: int, seed) -> np.ndarray:
        """Initial noise ``[B*N, 2, 32]``: scene b uses ``default_rng(seed[b])`` for a sequence of seeds,
        or ``default_rng([seed, b])`` for one integer seed (so a scene's samples do not depend on B)."""
        if np.ndim(seed) == 0:
            seeds = [[int(seed), b] for b in range(batch)]
        else:
            seeds = list(seed)
            if len(seeds) != batch:
                raise ValueError(f"seed: expected one integer or {batch} integers (one per scene), got {len(seeds)}")
        out = [np.random.default_rng(s).standard_normal((self.num_samples, 2, self.model.cfg.horizon)) for s in seeds]
        return np.concatenate(out).astype(np.float32)

    def _runner(self, batch: int, variant_ids: tuple, feeds: dict):
        backend = self.backend
        if backend == "bf16":
            from planners.sogudiff.runtime.bf16 import MIN_BATCH, padded_batch

            if batch >= MIN_BATCH:
                batch = padded_batch(batch)  # static shapes: one compiled graph per power of two
            else:
                backend = "fused" if self.packed is not None else "torch"
        key = (batch, variant_ids, backend)
        with self._lock:
            runner = self._runners.get(key)
            if runner is None:
                graph = SamplerGraph(self.model, variant_ids, self.mode, batch, self.num_samples, self.schedule)
                runner = RUNNERS[backend](graph, self, feeds)
                self._runners[key] = runner
        return runner

    def prepare(self, cond: dict, style, seed) -> dict:
        """Validated, normalised inputs of one call (numpy), incl. ``coef`` and ``noise``."""
        b = validate_cond(cond)
        style = validate_styles(style, b)
        coef = self.coefficients(style)
        used = tuple(int(i) for i in used_variants(coef))
        feeds = self.checkpoint.norm_stats.normalize_cond(cond)
        feeds.update(style=style.astype(np.float32), coef=coef[:, list(used)].astype(np.float32),
                     noise=self._noise(b, seed))
        return {"feeds": feeds, "batch": b, "variants": used}

    def sample(self, cond: dict, style, seed=0) -> np.ndarray:
        """Trajectories ``[B, N, 32, 2]`` (ego frame, metres) for ``B`` scenes.

        ``cond``: batched numpy arrays ``start [B,2]``, ``goal [B,2]``, ``obstacles [B,10,4]``,
        ``obstacle_mask [B,10]``, ``map [B,50,50]``, ``has_map [B]`` (ego frame, unnormalised);
        ``style [B,4]`` (or one [4] vector for B = 1) in [-1, 1]; ``seed``: an int, or one seed per
        scene (anything ``numpy.random.default_rng`` accepts; an int seed s gives scene b the seed
        ``[s, b]``).
        """
        p = self.prepare(cond, style, seed)
        runner = self._runner(p["batch"], p["variants"], p["feeds"])
        x = runner(p["feeds"])
        return self.checkpoint.norm_stats.denormalize_traj(x)
