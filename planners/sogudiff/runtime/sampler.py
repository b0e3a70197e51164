"""Fast guided sampling: the inference API for the SoGuDiff planner (paper Sec. IV-B, eq. (2)).

:class:`GuidedSampler` turns a batch of ego-frame scenes and styles into ``N`` candidate trajectories
per scene.  One call runs, for ``B`` scenes::

    encode tokens for B x V conditioning variants, cross-attention K/V      (once)
    x ~ N(0, I)  [B*N, 2, 32]
    for each of the 20 DDIM steps (95, 90, ..., 0):
        eps_v = eps_theta(x, k, variant v)   all V variants in one batched pass
        eps_hat = sum_v coef_v eps_v           (eq. (2), guidance.guidance_coefficients)
        x = c_x[k] x + c_eps[k] eps_hat        (DDIM, eta = 0)

Everything that depends only on the diffusion step (time MLP, per-block modulation, DDIM
coefficients) is computed once per sampler, everything that depends only on the conditioning
(token encoder, K/V) once per call; the U-Net layers before the first cross-attention see no
conditioning and run once per candidate rather than once per candidate and variant; the
unconditional variant is skipped when its coefficient ``1 - w_s`` is zero (w_s = 1), which leaves
the result unchanged.  Backends (all checked against each other in the tests):

* ``fused`` (default, CPU): the encoder and K/V in torch, then ONE numba call runs the whole DDIM
  loop with the CFG combination (:func:`_k_sample`: im2col-free convolutions as one matrix product per
  layer, fused LayerNorm + FiLM + SiLU, a vectorised float32 exp, no per-operator dispatch).  Lean
  configs only (the shipped ``default``); numba compiles it once (~30-40 s) and caches it on disk.
* ``torch``: :class:`SamplerGraph` in eager mode (any config, any device, e.g. the ``paper`` config on
  a GPU).
* ``onnx``: :class:`SamplerGraph` exported to ONE ONNX graph (the steps unrolled, CFG inside) and run
  by onnxruntime; the export costs ~15-50 s per (batch size, variant set) and process.
* ``bf16``: for batches of 4 or more scenes (``act_batch``), one denoising step in bfloat16 compiled by
  ``torch.compile`` (:mod:`planners.sogudiff.runtime.bf16`; AMX / AVX512-BF16 CPUs, a C++ compiler);
  smaller batches run ``fused``.

Compute budget (2-core Xeon, ``python -m planners.sogudiff.runtime.sampler``; B = 1, N = 5, per-axis mode with a
single-axis style, so 5 of the 6 variants; median of 30 calls, one thread; other jobs were running on
the machine, load average 2.5-4.5, so the numbers moved by up to +-40 % between runs):

=====================  ======  =========  =====================================  ===================
U-Net widths           params  MFLOP per  fused: 5 / 10 / 20 DDIM steps          20 steps: torch
                               sample-fwd                                        eager / onnxruntime
=====================  ======  =========  =====================================  ===================
(32, 48, 64)           0.47 M  2.1        7.6 / 18.5 / 22.6 ms (busier: 33 ms)
(32, 64, 96) default   0.68 M  3.7        13 / 23 / 31-44 ms                     74 ms / 37 ms
(64, 96, 128)          1.08 M  8.2        22 / 28 / 55 ms (busier: 73 ms)
paper (64, 128, 256)   22.2 M  425        (a GPU config)
=====================  ======  =========  =====================================  ===================

(FLOPs count matrix products and convolutions, 2 per multiply-add, K/V precomputed; with the shared
prefix the default runs 2.9 MFLOP per (candidate, variant) and step, plus 41 MFLOP of conditioning per
call; B = 8 scenes take ~44 ms per scene (a batch does not amortise: the cost is linear in B).)  Threads: on
this machine a second OpenMP/OpenBLAS thread made these small operators slower (up to 100x with other
jobs running), so the fused path runs on one thread whatever ``threads`` says; ``threads`` applies to
the torch and onnx backends.
"""

from __future__ import annotations

import io
import json
import threading
import warnings
from contextlib import contextmanager
from typing import Optional, Sequence, Union

import numba
import numpy as np
import torch
from torch import nn

from planners.sogudiff.data.dataset import validate_cond
from planners.sogudiff.model.diffusion import ddim_coefficients
from planners.sogudiff.model.guidance import (VARIANTS, check_mode, guidance_coefficients, used_variants,
                                        validate_styles)
from planners.sogudiff.model.network import SoGuDiffCheckpoint, SoGuDiffModel, load_checkpoint

BACKENDS = ("fused", "torch", "onnx", "bf16")
ONNX_OPSET = 18
_INPUTS = ("start", "goal", "obstacles", "obstacle_mask", "map", "has_map", "style", "coef", "noise")


class SamplerGraph(nn.Module):
    """The complete guided DDIM sampler for fixed (B, N, variants, steps) as one module.

    ``forward(start, goal, obstacles, obstacle_mask, map, has_map, style, coef, noise)`` with
    normalised conditioning ``[B, ...]``, ``style [B, 4]``, ``coef [B, V]`` (guidance coefficients of
    the chosen variants) and ``noise [B*N, 2, 32]``; returns the normalised samples ``[B, N, 2, 32]``.
    """

    def __init__(self, model: SoGuDiffModel, variant_ids: Sequence[int], mode: str, batch: int,
                 num_samples: int, timesteps: np.ndarray, c_x: np.ndarray, c_eps: np.ndarray):
        super().__init__()
        self.model = model
        variants = [VARIANTS[mode][i] for i in variant_ids]
        self.b, self.v, self.n = int(batch), len(variants), int(num_samples)
        scene_keep = torch.tensor([v.scene for v in variants], dtype=torch.bool)
        style_keep = torch.tensor([v.style for v in variants], dtype=torch.bool)
        self.register_buffer("scene_keep", scene_keep.repeat(self.b), persistent=False)
        self.register_buffer("style_keep", style_keep.repeat(self.b, 1), persistent=False)
        self.register_buffer("index", torch.arange(self.b).repeat_interleave(self.v), persistent=False)
        self.c_x = [float(c) for c in c_x]
        self.c_eps = [float(c) for c in c_eps]
        device = next(model.parameters()).device
        with torch.no_grad():
            self.time_terms = [model.unet.time_cache(torch.tensor([int(t)], device=device)) for t in timesteps]

    def forward(self, start, goal, obstacles, obstacle_mask, map, has_map, style, coef, noise):
        b, v, n = self.b, self.v, self.n
        cond = {"start": start, "goal": goal, "obstacles": obstacles, "obstacle_mask": obstacle_mask,
                "map": map, "has_map": has_map}
        kv, bias = self.model.context_cache(cond, style[self.index], self.scene_keep, self.style_keep, self.index)
        coef = coef.reshape(b, v, 1, 1, 1)
        x = noise
        for terms, c_x, c_eps in zip(self.time_terms, self.c_x, self.c_eps):
            eps = self.model.unet(x, terms, kv, bias, variants=v, group=n)
            eps_hat = (eps.reshape(b, v, n, 2, -1) * coef).sum(1).reshape(b * n, 2, -1)
            x = c_x * x + c_eps * eps_hat
        return x.reshape(b, n, 2, -1)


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


def export_onnx(graph: SamplerGraph, example: dict) -> bytes:
    """Trace ``graph`` (20 unrolled steps) to an ONNX model (bytes)."""
    args = tuple(torch.from_numpy(example[k]) for k in _INPUTS)
    buf = io.BytesIO()
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # the TorchScript exporter's deprecation notice and tracer hints
        with torch.no_grad():
            torch.onnx.export(graph, args, buf, input_names=list(_INPUTS), output_names=["samples"],
                              opset_version=ONNX_OPSET, dynamo=False, do_constant_folding=True)
    return buf.getvalue()


class _OnnxRunner:
    def __init__(self, onnx_bytes: bytes, threads: int):
        import onnxruntime as ort

        so = ort.SessionOptions()
        so.intra_op_num_threads = int(threads)
        so.inter_op_num_threads = 1
        so.execution_mode = ort.ExecutionMode.ORT_SEQUENTIAL
        so.graph_optimization_level = ort.GraphOptimizationLevel.ORT_ENABLE_ALL
        so.log_severity_level = 3
        self.session = ort.InferenceSession(onnx_bytes, so, providers=["CPUExecutionProvider"])
        self.names = [i.name for i in self.session.get_inputs()]

    def __call__(self, feeds: dict) -> np.ndarray:
        return self.session.run(None, {k: feeds[k] for k in self.names})[0]


class GuidedSampler:
    """N guided candidate trajectories per scene (the planner's diffusion stage).

    ``checkpoint``: a path or a loaded :class:`~planners.sogudiff.model.network.SoGuDiffCheckpoint`.
    ``mode``: ``per_axis`` (eq. (2), 6 variants) or ``joint`` (3 variants); a joint-trained checkpoint
    only supports ``joint``.  ``style_weight``: w (scalar or one per axis, default 5), normalised
    over the active axes when ``normalize_weights``; ``scene_weight``: w_s (default 1).
    ``threads``: intra-op threads of the torch / onnx backends (the fused one is single-threaded).
    ``backend``: ``fused`` (numba, default), ``torch`` (eager), ``onnx`` (onnxruntime) or ``bf16``
    (compiled bfloat16 for batches >= 4, ``fused`` below); ``device`` applies to the torch backend only.
    """

    def __init__(self, checkpoint: Union[str, "object", SoGuDiffCheckpoint], num_samples: int = 5,
                 ddim_steps: int = 20, mode: str = "per_axis", style_weight=5.0, scene_weight: float = 1.0,
                 normalize_weights: bool = True, threads: int = 2, backend: str = "fused", device: str = "cpu"):
        if backend not in BACKENDS:
            raise ValueError(f"backend = {backend!r}; allowed: {list(BACKENDS)}")
        if int(num_samples) < 1:
            raise ValueError(f"num_samples = {num_samples!r}; allowed: an integer >= 1")
        if int(threads) < 1:
            raise ValueError(f"threads = {threads!r}; allowed: an integer >= 1")
        if backend != "torch" and str(device) != "cpu":
            raise ValueError(f"device = {device!r} with backend={backend!r}; only backend='torch' runs on {device!r}")
        self.checkpoint = checkpoint if isinstance(checkpoint, SoGuDiffCheckpoint) else load_checkpoint(checkpoint)
        check_mode(mode, self.checkpoint.cfg_mode, source=f"checkpoint {self.checkpoint.path or '(in memory)'}")
        self.mode, self.backend, self.device = mode, backend, torch.device(device)
        self.num_samples, self.threads = int(num_samples), int(threads)
        self.ddim_steps = int(ddim_steps)
        self.timesteps, self.c_x, self.c_eps = ddim_coefficients(self.checkpoint.alphas_cumprod, self.ddim_steps)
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
        self._packed = None
        if backend == "fused" or (backend == "bf16" and not FusedUNet.unsupported(self.model.cfg)):
            self._packed = FusedUNet(self.model)
            self._fused_time_terms = self._packed.time_terms(self.timesteps)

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
                backend = "fused" if self._packed is not None else "torch"
        key = (batch, variant_ids, backend)
        with self._lock:
            runner = self._runners.get(key)
            if runner is None:
                graph = SamplerGraph(self.model, variant_ids, self.mode, batch, self.num_samples, self.timesteps,
                                     self.c_x, self.c_eps)
                if backend == "onnx":
                    runner = _OnnxRunner(export_onnx(graph, feeds), self.threads)
                elif backend == "fused":
                    runner = _FusedRunner(graph, self._packed, self._fused_time_terms, self.threads)
                elif backend == "bf16":
                    from planners.sogudiff.runtime.bf16 import BF16Runner

                    runner = BF16Runner(graph, self.threads)
                else:
                    runner = _TorchRunner(graph, self.threads, self.device)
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



# ----------------------------------------------------------------------------------------------
# Fused CPU runtime (numba): the whole guided DDIM loop in one compiled call
# ----------------------------------------------------------------------------------------------
_OP_PUSH, _OP_RES, _OP_ATTN, _OP_DOWN, _OP_UP = 0, 1, 2, 3, 4
_NONE = -1


class FusedUNet:
    """The denoiser's weights and layer plan packed for :func:`_fused_sample` (numba).

    Supports the lean configurations (``norm = layer``, ``skip_style = level`` with ``skip_merge =
    add``, cross-attention only: no self-attention, feed-forward or projections), i.e. the shipped
    ``default`` config; anything else raises and should use ``backend="torch"``.
    """

    @staticmethod
    def unsupported(cfg) -> list[str]:
        """The config keys that keep the fused runtime from running ``cfg`` (empty when it can)."""
        return [k for k, ok in (("norm", cfg.norm == "layer"), ("skip_style", cfg.skip_style == "level"),
                                ("skip_merge", cfg.skip_merge == "add"),
                                ("self_attention", not cfg.self_attention),
                                ("feed_forward", not cfg.feed_forward),
                                ("transformer_proj", not cfg.transformer_proj)) if not ok]

    def __init__(self, model: SoGuDiffModel):
        cfg = model.cfg
        unsupported = self.unsupported(cfg)
        if unsupported:
            keys = ", ".join(f"{k}={getattr(cfg, k)!r}" for k in unsupported)
            raise ValueError(f"backend='fused' does not support this model config ({keys}); "
                             f"use backend='torch' (or 'onnx')")
        self.cfg = cfg
        unet = model.unet
        self._arrays: list[np.ndarray] = []
        self.film = cfg.time_modulation == "film"

        def add(t, transpose=False) -> int:
            if t is None:
                return _NONE
            a = t.detach().cpu().float().numpy()
            a = a.T if transpose else a
            a = np.ascontiguousarray(a.reshape(a.shape[0], -1) if a.ndim > 1 else a.reshape(1, -1))
            self._arrays.append(a)
            return len(self._arrays) - 1

        def conv(mod) -> tuple[int, int]:
            k, c_in = mod.k, mod.c_in
            w = mod.weight.detach().reshape(k, c_in, -1).permute(1, 0, 2).reshape(c_in, -1)  # [C, k*Co]
            return add(w), add(mod.bias)

        plan = []
        self.res_modules = []
        for kind, idx, flags in unet.plan:
            row = [_NONE] * 16
            if kind == "push":
                row[0] = _OP_PUSH
            elif kind == "res":
                blk = unet.layers[idx]
                n1 = blk.norm1.norm
                n2 = blk.norm2.norm
                sc = conv(blk.shortcut) if blk.shortcut is not None else (_NONE, _NONE)
                row[:11] = [_OP_RES, add(n1.weight), add(n1.bias), *conv(blk.conv1),
                            add(n2.weight) if n2.elementwise_affine else _NONE,
                            add(n2.bias) if n2.elementwise_affine else _NONE, *conv(blk.conv2), *sc]
                row[13:16] = [len(self.res_modules), 1 if flags.get("skip") == "add" else 0, blk.conv1.k]
                self.res_modules.append(blk)
            elif kind == "attn":
                blk = unet.layers[idx]
                ca = blk.cross_attn
                row[:7] = [_OP_ATTN, add(blk.norm_ca.weight), add(blk.norm_ca.bias), add(ca.q.weight, True),
                           add(ca.out.weight, True), add(ca.out.bias), ca.heads]
            elif kind == "down":
                row[:3] = [_OP_DOWN, *conv(unet.layers[idx])]
            elif kind == "up":
                row[:3] = [_OP_UP, *(conv(unet.layers[idx]) if idx is not None else (_NONE, _NONE))]
            plan.append(row)
        self.plan = np.asarray(plan, dtype=np.int64)
        self.io = np.array([*conv(unet.conv_in), add(unet.norm_out.norm.weight), add(unet.norm_out.norm.bias),
                            *conv(unet.conv_out), cfg.kernel_size], dtype=np.int64)
        self.first_attention = int(unet.first_attention)
        offsets = np.cumsum([0] + [a.size for a in self._arrays])
        self.flat = np.concatenate([a.ravel() for a in self._arrays]).astype(np.float32)
        self.table = np.array([[offsets[i], a.shape[0], a.shape[1]] for i, a in enumerate(self._arrays)],
                              dtype=np.int64)
        self.c_max = max(cfg.channels)
        self.unet = unet

    def time_terms(self, timesteps: np.ndarray) -> np.ndarray:
        """``[steps, n_res, 2, c_max]``: per step and residual block (1 + scale, shift) for FiLM or (bias, 0)."""
        out = np.zeros((len(timesteps), len(self.res_modules), 2, self.c_max), dtype=np.float32)
        with torch.no_grad():
            for j, t in enumerate(timesteps):
                device = next(self.unet.parameters()).device
                terms = self.unet.time_cache(torch.tensor([int(t)], device=device))
                for r, tt in enumerate(terms):
                    for q, a in enumerate(tt):
                        v = a.reshape(-1).cpu().numpy()
                        out[j, r, q, :v.shape[0]] = v
        return out


_njit = numba.njit(cache=True, fastmath=True, nogil=True)



@_njit
def _k_weight(flat, table, i):
    off, r, c = table[i, 0], table[i, 1], table[i, 2]
    return flat[off:off + r * c].reshape((r, c))

@_njit
def _k_fast_exp(a):
    """In-place float32 exp of a 1-D array (Cody-Waite range reduction + degree-7 Taylor polynomial,
    relative error < 2e-7); vectorises, unlike the scalar libm call."""
    n = a.shape[0]
    ki = np.empty(n, dtype=np.int32)
    for i in range(n):
        x = min(max(a[i], np.float32(-87.0)), np.float32(88.0))
        zero = a[i] < np.float32(-87.0)
        k = np.floor(x * np.float32(1.4426950408889634) + np.float32(0.5))
        r = x - k * np.float32(0.693145751953125) - k * np.float32(1.428606765330187e-06)
        p = np.float32(1.0 / 5040.0)
        p = p * r + np.float32(1.0 / 720.0)
        p = p * r + np.float32(1.0 / 120.0)
        p = p * r + np.float32(1.0 / 24.0)
        p = p * r + np.float32(1.0 / 6.0)
        p = p * r + np.float32(0.5)
        p = p * r + np.float32(1.0)
        p = p * r + np.float32(1.0)
        a[i] = np.float32(0.0) if zero else p
        ki[i] = (np.int32(k) + np.int32(127)) << 23
    scale = ki.view(np.float32)
    for i in range(n):
        a[i] *= scale[i]

@_njit
def _k_silu_(a):
    """In-place SiLU y / (1 + exp(-y)) of a 1-D array."""
    e = -a
    _k_fast_exp(e)
    for i in range(a.shape[0]):
        a[i] = a[i] / (np.float32(1.0) + e[i])

@_njit
def _k_norm_act(x, g, b, scale, shift, act, eps):
    """LayerNorm over channels of ``x [M, L, C]`` (+ affine g/b) (+ FiLM scale/shift) (+ SiLU)."""
    m_, l_, c_ = x.shape
    rows = m_ * l_
    x2 = x.reshape((rows, c_))
    out = np.empty((rows, c_), dtype=np.float32)
    inv_c = np.float32(1.0 / c_)
    affine, film = g.size > 0, scale.size > 0
    for r in range(rows):
        row = x2[r]
        mean = np.float32(0.0)
        for c in range(c_):
            mean += row[c]
        mean *= inv_c
        var = np.float32(0.0)
        for c in range(c_):
            d = row[c] - mean
            var += d * d
        inv = np.float32(1.0) / np.sqrt(var * inv_c + np.float32(eps))
        o = out[r]
        for c in range(c_):
            o[c] = (row[c] - mean) * inv
        if affine:
            for c in range(c_):
                o[c] = o[c] * g[0, c] + b[0, c]
        if film:
            for c in range(c_):
                o[c] = o[c] * scale[c] + shift[c]
    if act:
        _k_silu_(out.reshape(rows * c_))
    return out.reshape((m_, l_, c_))

@_njit
def _k_dot(a, w, scenes):
    """``a @ w`` as one matrix product per scene (``a``'s rows split into ``scenes`` equal blocks): a row's
    result then depends only on its own scene, bit for bit, whatever the batch size."""
    rows = a.shape[0] // scenes
    out = np.empty((a.shape[0], w.shape[1]), dtype=np.float32)
    for s in range(scenes):
        out[s * rows:(s + 1) * rows] = np.dot(a[s * rows:(s + 1) * rows], w)
    return out

@_njit
def _k_conv(x, w, b, k, stride, scenes):
    """Zero-padded 1-D convolution over time of ``x [M, L, C]``; ``w [C, k*Co]`` holds the taps side by
    side.  Stride 1: one matrix product for all taps, then a shifted sum; stride 2: im2col.  The
    products run per scene (:func:`_k_dot`)."""
    m_, l_, c_ = x.shape
    pad = k // 2
    co = w.shape[1] // k
    x2 = x.reshape((m_ * l_, c_))
    if stride == 1:
        y = _k_dot(x2, w, scenes)
        out = np.empty((m_ * l_, co), dtype=np.float32)
        for m in range(m_):
            base = m * l_
            for t in range(l_):
                o = out[base + t]
                for c in range(co):
                    o[c] = b[0, c]
                for j in range(k):
                    s = t + j - pad
                    if s >= 0 and s < l_:
                        yr = y[base + s]
                        off = j * co
                        for c in range(co):
                            o[c] += yr[off + c]
        return out.reshape((m_, l_, co))
    lo = (l_ + 2 * pad - k) // stride + 1
    u = np.zeros((m_ * lo, k * c_), dtype=np.float32)
    for m in range(m_):
        for o in range(lo):
            ur = u[m * lo + o]
            for j in range(k):
                s = o * stride + j - pad
                if s >= 0 and s < l_:
                    xr = x2[m * l_ + s]
                    for c in range(c_):
                        ur[j * c_ + c] = xr[c]
    wt = np.empty((k * c_, co), dtype=np.float32)  # taps stacked vertically for im2col
    for j in range(k):
        for c in range(c_):
            for q in range(co):
                wt[j * c_ + c, q] = w[c, j * co + q]
    out = _k_dot(u, wt, scenes)
    for r in range(out.shape[0]):
        for c in range(co):
            out[r, c] += b[0, c]
    return out.reshape((m_, lo, co))

@_njit
def _k_expand(h, s_, v_, n_):
    """``[S*N, L, C]`` -> ``[S*V*N, L, C]`` ordered (scene, variant, candidate)."""
    out = np.empty((s_ * v_ * n_, h.shape[1], h.shape[2]), dtype=np.float32)
    for s in range(s_):
        for v in range(v_):
            for n in range(n_):
                out[(s * v_ + v) * n_ + n] = h[s * n_ + n]
    return out

@_njit
def _k_attention(h, g, b, wq, wo, bo, heads, keys, values, bias, group, scenes):
    """``h + Out(softmax(Q K + bias) V)`` with ``Q = LN(h) Wq``; ``group`` rows share a token set."""
    m_, l_, c_ = h.shape
    q = _k_dot(_k_norm_act(h, g, b, np.empty(0, np.float32), np.empty(0, np.float32), False, 1e-5)
               .reshape((m_ * l_, c_)), wq, scenes)
    sets = m_ // group
    q3 = q.reshape((sets, group * l_, c_))
    dh = c_ // heads
    o = np.empty((sets, group * l_, c_), dtype=np.float32)
    n_tok = bias.shape[1]
    for r in range(sets):
        for hd in range(heads):
            if heads == 1:
                qh = q3[r]
            else:
                qh = np.ascontiguousarray(q3[r, :, hd * dh:(hd + 1) * dh])
            sc = np.dot(qh, keys[r, hd])
            for i in range(sc.shape[0]):
                mx = np.float32(-np.inf)
                for j in range(n_tok):
                    sc[i, j] += bias[r, j]
                    mx = max(mx, sc[i, j])
                for j in range(n_tok):
                    sc[i, j] -= mx
            _k_fast_exp(sc.reshape(sc.size))
            for i in range(sc.shape[0]):
                tot = np.float32(0.0)
                for j in range(n_tok):
                    tot += sc[i, j]
                inv = np.float32(1.0) / tot
                for j in range(n_tok):
                    sc[i, j] *= inv
            oh = np.dot(sc, values[r, hd])
            if heads == 1:
                o[r] = oh
            else:
                o[r, :, hd * dh:(hd + 1) * dh] = oh
    out = _k_dot(o.reshape((m_ * l_, c_)), wo, scenes).reshape((m_, l_, c_))
    for m in range(m_):
        for t in range(l_):
            for c in range(c_):
                out[m, t, c] += bo[0, c] + h[m, t, c]
    return out

@_njit
def _k_sample(x0, flat, table, plan, io, first_attention, film, time_terms, c_x, c_eps, kflat, kvtab, bias, coef,
           s_, v_, n_):
    """All DDIM steps: ``x0 [S*N, L, c_io]`` (patched, channels-last) -> final sample, same layout."""
    empty = np.empty(0, np.float32)
    x = x0.copy()
    n_tok = bias.shape[1]
    sets = s_ * v_
    for step in range(c_x.shape[0]):
        h = _k_conv(x, _k_weight(flat, table, io[0]), _k_weight(flat, table, io[1]), io[6], 1, s_)
        skips = [h]
        skips.pop()
        attn_i = 0
        for p in range(plan.shape[0]):
            if p == first_attention and v_ > 1:
                h = _k_expand(h, s_, v_, n_)
                for i in range(len(skips)):
                    skips[i] = _k_expand(skips[i], s_, v_, n_)
            op = plan[p, 0]
            if op == 0:
                skips.append(h)
            elif op == 1:
                k = plan[p, 15]
                a = _k_norm_act(h, _k_weight(flat, table, plan[p, 1]), _k_weight(flat, table, plan[p, 2]), empty, empty,
                             True, 1e-5)
                a = _k_conv(a, _k_weight(flat, table, plan[p, 3]), _k_weight(flat, table, plan[p, 4]), k, 1, s_)
                tt = time_terms[step, plan[p, 13]]
                co = a.shape[2]
                if film:
                    a = _k_norm_act(a, empty.reshape((0, 0)), empty.reshape((0, 0)), tt[0, :co], tt[1, :co], True,
                                 1e-5)
                else:
                    for m in range(a.shape[0]):
                        for t in range(a.shape[1]):
                            for c in range(co):
                                a[m, t, c] += tt[0, c]
                    a = _k_norm_act(a, _k_weight(flat, table, plan[p, 5]), _k_weight(flat, table, plan[p, 6]), empty,
                                 empty, True, 1e-5)
                a = _k_conv(a, _k_weight(flat, table, plan[p, 7]), _k_weight(flat, table, plan[p, 8]), k, 1, s_)
                if plan[p, 9] >= 0:
                    a += _k_conv(h, _k_weight(flat, table, plan[p, 9]), _k_weight(flat, table, plan[p, 10]), 1, 1, s_)
                else:
                    a += h
                if plan[p, 14] == 1:
                    a += skips.pop()
                h = a
            elif op == 2:
                rk = kvtab[attn_i]
                c = h.shape[2]
                heads = plan[p, 6]
                dh = c // heads
                keys = kflat[rk[0]:rk[0] + sets * c * n_tok].reshape((sets, heads, dh, n_tok))
                values = kflat[rk[1]:rk[1] + sets * c * n_tok].reshape((sets, heads, n_tok, dh))
                h = _k_attention(h, _k_weight(flat, table, plan[p, 1]), _k_weight(flat, table, plan[p, 2]),
                              _k_weight(flat, table, plan[p, 3]), _k_weight(flat, table, plan[p, 4]),
                              _k_weight(flat, table, plan[p, 5]), heads, keys, values, bias, h.shape[0] // sets, s_)
                attn_i += 1
            elif op == 3:
                h = _k_conv(h, _k_weight(flat, table, plan[p, 1]), _k_weight(flat, table, plan[p, 2]), 3, 2, s_)
            elif op == 4:
                up = np.empty((h.shape[0], 2 * h.shape[1], h.shape[2]), dtype=np.float32)
                for m in range(h.shape[0]):
                    for t in range(h.shape[1]):
                        up[m, 2 * t] = h[m, t]
                        up[m, 2 * t + 1] = h[m, t]
                h = up
                if plan[p, 1] >= 0:
                    h = _k_conv(h, _k_weight(flat, table, plan[p, 1]), _k_weight(flat, table, plan[p, 2]), 3, 1, s_)
        a = _k_norm_act(h, _k_weight(flat, table, io[2]), _k_weight(flat, table, io[3]), empty, empty, True, 1e-5)
        e = _k_conv(a, _k_weight(flat, table, io[4]), _k_weight(flat, table, io[5]), io[6], 1, s_)
        for s in range(s_):
            for n in range(n_):
                row = s * n_ + n
                for t in range(x.shape[1]):
                    for c in range(x.shape[2]):
                        acc = 0.0
                        for v in range(v_):
                            acc += coef[s, v] * e[(s * v_ + v) * n_ + n, t, c]
                        x[row, t, c] = c_x[step] * x[row, t, c] + c_eps[step] * acc
    return x



_KERNELS: dict = {}


def _scipy_openblas():
    """ctypes handle of the OpenBLAS that scipy (hence numba's ``np.dot``) calls, or None if not found."""
    if "blas" not in _KERNELS:
        import ctypes
        from pathlib import Path

        import scipy

        lib = None
        for path in sorted((Path(scipy.__file__).resolve().parent.parent / "scipy.libs").glob("libscipy_openblas*")):
            try:
                cand = ctypes.CDLL(str(path))
                cand.scipy_openblas_get_num_threads.restype = ctypes.c_int
                cand.scipy_openblas_set_num_threads.argtypes = [ctypes.c_int]
                lib = cand
                break
            except (OSError, AttributeError):
                continue
        _KERNELS["blas"] = lib
    return _KERNELS["blas"]


@contextmanager
def blas_threads(n: int):
    """Run numba's BLAS calls with ``n`` threads (multi-threaded OpenBLAS on these small matrices is up to
    100x slower on a busy 2-core machine), restoring the previous setting afterwards."""
    lib = _scipy_openblas()
    if lib is None:
        yield
        return
    old = lib.scipy_openblas_get_num_threads()
    lib.scipy_openblas_set_num_threads(int(n))
    try:
        yield
    finally:
        lib.scipy_openblas_set_num_threads(old)


def fused_kernels():
    """The sampling kernel (numba compiles it on first use and caches the machine code on disk)."""
    return _k_sample


def scene_context(graph: SamplerGraph, feeds: dict):
    """The cross-attention K/V and key bias of every scene of a batch, each scene encoded on its own.

    One encoder call per scene costs a little batching, but a scene's context is then bit for bit the
    same in any batch (a batched matrix product may round the same row differently at another batch
    size), so an episode's samples do not depend on its batch-mates.
    """
    v = graph.v
    t = {k: torch.from_numpy(feeds[k]) for k in _INPUTS}
    style = t["style"][graph.index]
    zero = torch.zeros(v, dtype=graph.index.dtype)
    kvs, biases = [], []
    for b in range(graph.b):
        rows = slice(b * v, (b + 1) * v)
        cond = {k: t[k][b:b + 1] for k in _INPUTS[:6]}
        kv, bias = graph.model.context_cache(cond, style[rows], graph.scene_keep[rows], graph.style_keep[rows], zero)
        kvs.append(kv)
        biases.append(bias)
    kv = [(torch.cat([s[i][0] for s in kvs]), torch.cat([s[i][1] for s in kvs])) for i in range(len(kvs[0]))]
    return kv, torch.cat(biases)


class _FusedRunner:
    """Encoder and K/V in torch (once per call), then the numba kernel for the whole DDIM loop."""

    def __init__(self, graph: SamplerGraph, packed: FusedUNet, time_terms: np.ndarray, threads: int):
        self.graph, self.packed, self.time_terms, self.threads = graph, packed, time_terms, threads
        self.kernel = fused_kernels()

    def __call__(self, feeds: dict) -> np.ndarray:
        g, p = self.graph, self.packed
        # one thread: at these sizes a second OpenMP thread only adds synchronisation, and on a busy
        # 2-core machine it made the encoder ~100x slower (spin-waiting on a descheduled thread)
        with torch_threads(1), torch.inference_mode():
            kv, bias = scene_context(g, feeds)
        parts, table, off = [], [], 0
        for k, v in kv:
            kk, vv = k.numpy().ravel(), v.numpy().ravel()
            table.append([off, off + kk.size])
            parts += [kk, vv]
            off += kk.size + vv.size
        kflat = np.concatenate(parts).astype(np.float32)
        bias2 = np.ascontiguousarray(bias.numpy().reshape(bias.shape[0], -1), dtype=np.float32)
        cfg = p.cfg
        x0 = np.ascontiguousarray(feeds["noise"].transpose(0, 2, 1).reshape(g.b * g.n, cfg.horizon // cfg.patch,
                                                                            2 * cfg.patch))
        with blas_threads(1):
            x = self.kernel(x0, p.flat, p.table, p.plan, p.io, p.first_attention, p.film, self.time_terms,
                            np.asarray(g.c_x, np.float32), np.asarray(g.c_eps, np.float32), kflat,
                            np.asarray(table, np.int64), bias2, np.ascontiguousarray(feeds["coef"], np.float32),
                            g.b, g.v, g.n)
        return x.reshape(g.b, g.n, cfg.horizon, 2).transpose(0, 1, 3, 2)


class _TorchRunner:
    def __init__(self, graph: SamplerGraph, threads: int, device):
        self.graph, self.threads, self.device = graph.to(device), threads, device

    def __call__(self, feeds: dict) -> np.ndarray:
        with torch_threads(self.threads), torch.inference_mode():
            args = [torch.from_numpy(feeds[k]).to(self.device) for k in _INPUTS]
            return self.graph(*args).cpu().numpy()


# ----------------------------------------------------------------------------------------------
# Benchmark: python -m planners.sogudiff.runtime.sampler [--config default] [--backend fused] ...
# ----------------------------------------------------------------------------------------------
def count_flops(model: SoGuDiffModel, num_samples: int = 5, variants: int = 6, batch: int = 1) -> dict:
    """FLOPs (2 per multiply-add, matrix products and convolutions only) of one sample-forward of the
    U-Net (K/V precomputed), of one batched denoising step as the sampler runs it (prefix shared over the
    variants), and of the conditioning (token encoder + K/V) per call."""
    from torch.utils.flop_counter import FlopCounterMode

    from planners.sogudiff.model.guidance import VARIANTS

    var = VARIANTS["per_axis"][-variants:]
    bv = batch * len(var)
    cond = {"start": torch.zeros(batch, 2), "goal": torch.ones(batch, 2), "obstacles": torch.zeros(batch, 10, 4),
            "obstacle_mask": torch.ones(batch, 10, dtype=torch.bool), "map": torch.zeros(batch, 50, 50),
            "has_map": torch.ones(batch, dtype=torch.bool)}
    scene_keep = torch.tensor([v.scene for v in var] * batch)
    style_keep = torch.tensor([v.style for v in var] * batch)
    index = torch.arange(batch).repeat_interleave(len(var))
    with torch.no_grad():
        with FlopCounterMode(display=False) as fc:
            kv, bias = model.context_cache(cond, torch.zeros(bv, 4), scene_keep, style_keep, index)
        ctx = fc.get_total_flops()
        tt = model.unet.time_cache(torch.tensor([50]))
        with FlopCounterMode(display=False) as fc:
            model.unet(torch.zeros(batch * num_samples, 2, model.cfg.horizon), tt, kv, bias, variants=len(var),
                       group=num_samples)
        step = fc.get_total_flops()
        kv1 = [(k[:1], v[:1]) for k, v in kv]
        with FlopCounterMode(display=False) as fc:
            model.unet(torch.zeros(1, 2, model.cfg.horizon), tt, kv1, bias[:1])
        single = fc.get_total_flops()
    return {"per_sample_forward": single, "per_step": step, "conditioning": ctx,
            "per_step_per_sample_forward": step / (batch * num_samples * len(var))}


def benchmark(sampler: GuidedSampler, batch: int = 1, calls: int = 30, style=(0.5, 0.0, 0.0, 0.0), seed: int = 0,
              warmup: int = 3) -> dict:
    """Latency of ``sampler.sample`` on a fixed scene (1-3 pedestrians, a map): wall-clock median,
    10th/90th percentiles and process CPU time, in milliseconds, over ``calls`` calls after ``warmup``."""
    import time

    rng = np.random.default_rng(seed)
    mask = np.zeros((batch, 10), bool)
    mask[:, :3] = True
    cond = {"start": np.tile([0.6, 0.0], (batch, 1)), "goal": rng.uniform(2, 6, (batch, 2)),
            "obstacles": np.where(mask[..., None], rng.normal(0, 2, (batch, 10, 4)), 0.0), "obstacle_mask": mask,
            "map": (rng.random((batch, 50, 50)) > 0.9).astype(np.uint8), "has_map": np.ones(batch, bool)}
    styles = np.tile(np.asarray(style, float), (batch, 1))
    t0 = time.perf_counter()
    sampler.sample(cond, styles, seed=seed)
    first = time.perf_counter() - t0
    for i in range(warmup - 1):
        sampler.sample(cond, styles, seed=seed + i)
    wall, cpu = [], []
    for i in range(calls):
        t, c = time.perf_counter(), time.process_time()
        sampler.sample(cond, styles, seed=seed + i)
        wall.append(time.perf_counter() - t)
        cpu.append(time.process_time() - c)
    wall, cpu = np.array(wall) * 1e3, np.array(cpu) * 1e3
    return {"first_call_s": first, "median_ms": float(np.median(wall)), "p10_ms": float(np.percentile(wall, 10)),
            "p90_ms": float(np.percentile(wall, 90)), "cpu_median_ms": float(np.median(cpu)), "calls": calls}


def _main(argv=None):
    import argparse
    import os
    from pathlib import Path

    import yaml

    from planners.sogudiff.data.dataset import NormStats
    from planners.sogudiff.model.diffusion import alphas_cumprod
    from planners.sogudiff.model.network import ModelConfig, count_parameters

    ap = argparse.ArgumentParser(description="Latency of one guided sample (N candidates, DDIM, per-axis CFG)")
    ap.add_argument("--checkpoint", default=None, help="a checkpoint (default: random weights of --config)")
    ap.add_argument("--config", default="default", help="conf/sogudiff_model/<name>.yaml")
    ap.add_argument("--channels", action="append", default=None,
                    help="override the U-Net widths, e.g. 32,48,64 (repeat for a trade-off table)")
    ap.add_argument("--backend", default="fused", choices=BACKENDS)
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--steps", type=int, nargs="+", default=[5, 10, 20])
    ap.add_argument("--batch", type=int, default=1)
    ap.add_argument("--num-samples", type=int, default=5)
    ap.add_argument("--calls", type=int, default=30)
    args = ap.parse_args(argv)
    conf_dir = Path(__file__).resolve().parents[2] / "conf" / "sogudiff_model"
    rows = []
    widths = args.channels or [None]
    for width in widths:
        if args.checkpoint:
            ck = load_checkpoint(args.checkpoint)
        else:
            d = yaml.safe_load((conf_dir / f"{args.config}.yaml").read_text())
            if width:
                d["channels"] = [int(c) for c in width.split(",")]
            torch.manual_seed(0)
            cfg = ModelConfig.from_dict(d)
            ck = SoGuDiffCheckpoint(model=SoGuDiffModel(cfg).eval(), config=cfg, norm_stats=NormStats.identity(),
                                    cfg_mode="union", alphas_cumprod=alphas_cumprod())
        fl = count_flops(ck.model, args.num_samples, variants=5, batch=args.batch)
        for steps in args.steps:
            sampler = GuidedSampler(ck, num_samples=args.num_samples, ddim_steps=steps, threads=args.threads,
                                    backend=args.backend)
            r = benchmark(sampler, batch=args.batch, calls=args.calls)
            rows.append({"channels": list(ck.config.channels), "params_M": count_parameters(ck.model) / 1e6,
                         "MFLOP_sample_fwd": fl["per_sample_forward"] / 1e6,
                         "MFLOP_step_eff": fl["per_step"] / 1e6, "MFLOP_cond": fl["conditioning"] / 1e6,
                         "steps": steps, **r})
            print(json.dumps(rows[-1]), flush=True)
    load = os.getloadavg()[0] if hasattr(os, "getloadavg") else float("nan")
    print(f"\nbackend={args.backend} threads={args.threads} B={args.batch} N={args.num_samples} "
          f"(load average {load:.2f} on {os.cpu_count()} CPUs)")
    print("| U-Net widths | params | MFLOP/sample-fwd | DDIM steps | median ms | p10 | p90 | CPU ms |")
    print("|---|---|---|---|---|---|---|---|")
    for r in rows:
        print(f"| {tuple(r['channels'])} | {r['params_M']:.2f} M | {r['MFLOP_sample_fwd']:.2f} | {r['steps']} | "
              f"{r['median_ms']:.1f} | {r['p10_ms']:.1f} | {r['p90_ms']:.1f} | {r['cpu_median_ms']:.1f} |")
    return rows


if __name__ == "__main__":
    _main()
