"""The ``fused`` backend (CPU, numba): the encoder and K/V in traced torch, then the whole guided sampling
loop (DDIM or DPM-Solver++ 2M) in one compiled call."""

from __future__ import annotations

from contextlib import contextmanager

import numba
import numpy as np
import torch

from planners.sogudiff.model.network import SoGuDiffModel
from planners.sogudiff.runtime.graph import INPUTS, SamplerGraph, torch_threads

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
    """``a @ w`` as one matrix product per scene (``a``'s rows split into ``scenes`` equal blocks).

    OpenBLAS picks its kernel by the size of a product (a small-product kernel below about 10^6
    multiply-adds, and blockings that depend on the row count above), and kernels round a row differently,
    so a scene came out differently alone and inside a batch.  One product per scene is the same call at
    every batch size: a scene's result is bit for bit independent of its batch-mates.
    """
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
def _k_sample(x0, flat, table, plan, io, first_attention, film, time_terms, c_x, c_eps, c_d, alpha, sigma, kflat,
              kvtab, bias, coef, s_, v_, n_):
    """All sampler steps: ``x0 [S*N, L, c_io]`` (patched, channels-last) -> final sample, same layout.

    The update is DDIM's, plus ``c_d[k] (d_k - d_{k-1})`` (DPM-Solver++ 2M) where some ``c_d`` is non-zero."""
    empty = np.empty(0, np.float32)
    x = x0.copy()
    multistep = False
    for step in range(c_d.shape[0]):
        multistep = multistep or c_d[step] != 0.0
    d_prev = np.zeros_like(x)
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
                        if multistep:
                            d = (x[row, t, c] - sigma[step] * acc) / alpha[step]
                            x[row, t, c] = c_x[step] * x[row, t, c] + c_eps[step] * acc + c_d[step] * (
                                d - d_prev[row, t, c])
                            d_prev[row, t, c] = d
                        else:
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


class SceneContext(torch.nn.Module):
    """The cross-attention K/V and key bias of ONE scene's conditioning variants (``graph.v`` of them), as
    a module of tensors only, so that it can be traced: ``forward(start, goal, obstacles, obstacle_mask,
    map, has_map, style)`` with the scene's rows (``style [V, 4]``) returns ``[k_1, v_1, ..., k_A, v_A,
    bias]``.  Tracing records the same operators eager mode runs (so the same numbers, bit for bit) and
    drops the Python cost of ~150 small module calls, about 40 % of the encoder's time at batch size 1."""

    def __init__(self, graph: SamplerGraph):
        super().__init__()
        self.model = graph.model
        self.register_buffer("scene_keep", graph.scene_keep[:graph.v].clone(), persistent=False)
        self.register_buffer("style_keep", graph.style_keep[:graph.v].clone(), persistent=False)
        self.register_buffer("index", torch.zeros(graph.v, dtype=graph.index.dtype), persistent=False)

    def forward(self, start, goal, obstacles, obstacle_mask, map, has_map, style):
        cond = {"start": start, "goal": goal, "obstacles": obstacles, "obstacle_mask": obstacle_mask, "map": map,
                "has_map": has_map}
        kv, bias = self.model.context_cache(cond, style, self.scene_keep, self.style_keep, self.index)
        return [t for pair in kv for t in pair] + [bias]


def trace_scene_context(graph: SamplerGraph, feeds: dict):
    """:class:`SceneContext` traced on the first scene of ``feeds`` (shapes are those of every scene)."""
    import warnings

    module = SceneContext(graph).eval()
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # the tracer's notes on constants it records
        return torch.jit.trace(module, _scene_args(graph, _tensors(feeds), 0), check_trace=False)


def _tensors(feeds: dict) -> dict:
    """The conditioning feeds (and ``style``) as tensors sharing the arrays' memory."""
    return {k: torch.from_numpy(feeds[k]) for k in INPUTS[:7]}


def _scene_args(graph: SamplerGraph, t: dict, b: int) -> tuple:
    return tuple(t[k][b:b + 1] for k in INPUTS[:6]) + (t["style"][b:b + 1].expand(graph.v, -1),)


def scene_context(graph: SamplerGraph, feeds: dict, encode=None):
    """The cross-attention K/V and key bias of every scene of a batch, each scene encoded on its own.

    One encoder call per scene costs a little batching, but a scene's context is then bit for bit the
    same in any batch (a batched matrix product may round the same row differently at another batch
    size), so an episode's samples do not depend on its batch-mates.  ``encode``: a traced
    :class:`SceneContext` (default: the module in eager mode).
    """
    encode = encode or SceneContext(graph)
    t = _tensors(feeds)
    outs = [encode(*_scene_args(graph, t, b)) for b in range(graph.b)]
    kv = [(torch.cat([o[2 * i] for o in outs]), torch.cat([o[2 * i + 1] for o in outs]))
          for i in range((len(outs[0]) - 1) // 2)]
    return kv, torch.cat([o[-1] for o in outs])


def _kernel_context(kv, bias, rows: slice) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The kernel's K/V buffer, its offsets and the key bias for the token sets ``rows`` (scene-major)."""
    parts, table, off = [], [], 0
    for k, v in kv:
        kk, vv = k[rows].numpy().ravel(), v[rows].numpy().ravel()
        table.append([off, off + kk.size])
        parts += [kk, vv]
        off += kk.size + vv.size
    bias2 = bias[rows].numpy()
    return (np.concatenate(parts).astype(np.float32), np.asarray(table, np.int64),
            np.ascontiguousarray(bias2.reshape(bias2.shape[0], -1), dtype=np.float32))


class FusedRunner:
    """Encoder and K/V in torch (once per call), then the numba kernel for the whole sampling loop.

    ``scene_threads > 1`` splits a batch's scenes into that many contiguous groups and runs the kernel on
    each in its own thread (the kernel releases the GIL).  Every scene runs its own matrix products in
    any group, so the samples are bit for bit those of one thread; the encoder stays on one thread."""

    def __init__(self, graph: SamplerGraph, packed: FusedUNet, time_terms: np.ndarray, threads: int,
                 scene_threads: int = 1):
        self.graph, self.packed, self.time_terms, self.threads = graph, packed, time_terms, threads
        self.scene_threads = max(1, min(int(scene_threads), graph.b))
        self.kernel = fused_kernels()
        self.encode = None  # traced on the first call
        self._pool = None

    def _run(self, x0, kv, bias, coef, scenes: slice) -> np.ndarray:
        g, p = self.graph, self.packed
        kflat, table, bias2 = _kernel_context(kv, bias, slice(scenes.start * g.v, scenes.stop * g.v))
        return self.kernel(x0[scenes.start * g.n:scenes.stop * g.n], p.flat, p.table, p.plan, p.io,
                           p.first_attention, p.film, self.time_terms, np.asarray(g.c_x, np.float32),
                           np.asarray(g.c_eps, np.float32), np.asarray(g.c_d, np.float32),
                           np.asarray(g.alpha, np.float32), np.asarray(g.sigma, np.float32), kflat, table,
                           bias2, np.ascontiguousarray(coef[scenes], np.float32), scenes.stop - scenes.start, g.v,
                           g.n)

    def __call__(self, feeds: dict) -> np.ndarray:
        g, p = self.graph, self.packed
        # one thread: at these sizes a second OpenMP thread only adds synchronisation, and on a busy
        # 2-core machine it made the encoder ~100x slower (spin-waiting on a descheduled thread)
        with torch_threads(1), torch.inference_mode():
            if self.encode is None:
                self.encode = trace_scene_context(g, feeds)
            kv, bias = scene_context(g, feeds, self.encode)
        cfg = p.cfg
        x0 = np.ascontiguousarray(feeds["noise"].transpose(0, 2, 1).reshape(g.b * g.n, cfg.horizon // cfg.patch,
                                                                            2 * cfg.patch))
        coef = feeds["coef"]
        with blas_threads(1):  # set once here: the scene threads share OpenBLAS's (global) setting
            if self.scene_threads == 1:
                x = self._run(x0, kv, bias, coef, slice(0, g.b))
            else:
                from concurrent.futures import ThreadPoolExecutor

                if self._pool is None:
                    self._pool = ThreadPoolExecutor(self.scene_threads, thread_name_prefix="sogudiff-scenes")
                bounds = np.linspace(0, g.b, self.scene_threads + 1).round().astype(int)
                groups = [slice(int(a), int(b)) for a, b in zip(bounds[:-1], bounds[1:]) if b > a]
                x = np.concatenate(list(self._pool.map(lambda sc: self._run(x0, kv, bias, coef, sc), groups)))
        return x.reshape(g.b, g.n, cfg.horizon, 2).transpose(0, 1, 3, 2)
