"""Fast guided sampling: the inference API for the SoGuDiff planner (paper Sec. IV-B, eq. (2)).

:class:`GuidedSampler` turns a batch of ego-frame scenes and styles into ``N`` candidate trajectories
per scene.  One call runs, for ``B`` scenes::

    encode tokens for B x V conditioning variants, cross-attention K/V      (once)
    x ~ N(0, I)  [B*N, 2, 32]
    for each of the 20 DDIM steps (95, 90, ..., 0):
        eps_v = eps_theta(x, k, variant v)   all V variants in one batched pass
        eps_hat = sum_v coef_v eps_v           (eq. (2), guidance.guidance_coefficients)
        x = c_x[k] x + c_eps[k] eps_hat        (DDIM, eta = 0)
          [+ c_d[k] (d_k - d_{k-1})]           (solver = dpmpp_2m: DPM-Solver++ 2M, fewer steps)

Everything that depends only on the diffusion step (time MLP, per-block modulation, DDIM
coefficients) is computed once per sampler, everything that depends only on the conditioning
(token encoder, K/V) once per call; the U-Net layers before the first cross-attention see no
conditioning and run once per candidate rather than once per candidate and variant; the
unconditional variant is skipped when its coefficient ``1 - w_s`` is zero (w_s = 1), which leaves
the result unchanged.

The package: :mod:`~planners.sogudiff.runtime.graph` (the sampler as one torch module, the inputs'
names, the runner interface), one module per backend (each imports only ``graph``, never another
backend) and :mod:`~planners.sogudiff.runtime.sampler` (:class:`GuidedSampler` and the backend
registry).  Backends (all checked against each other in the tests):

* ``fused`` (default, CPU): the encoder and K/V in torch (traced once per runner, which drops the Python
  cost of its small modules at batch size 1), then ONE numba call runs the whole sampling
  loop with the CFG combination (:mod:`planners.sogudiff.runtime.fused`: im2col-free convolutions as
  one matrix product per layer, fused LayerNorm + FiLM + SiLU, a vectorised float32 exp, no per-operator
  dispatch).  Lean
  configs only (the shipped ``default``); numba compiles it once (~30-40 s) and caches it on disk.
* ``torch``: :class:`~planners.sogudiff.runtime.graph.SamplerGraph` in eager mode (any config, any
  device, e.g. the ``paper`` config on a GPU).
* ``onnx``: :class:`SamplerGraph` exported to ONE ONNX graph (the steps unrolled, CFG inside) and run
  by onnxruntime; the export costs ~15-50 s per (batch size, variant set) and process.
* ``bf16``: for batches of 4 or more scenes (``act_batch``), one denoising step in bfloat16 compiled by
  ``torch.compile`` (:mod:`planners.sogudiff.runtime.bf16`; AMX / AVX512-BF16 CPUs, a C++ compiler);
  smaller batches run ``fused``.

Compute budget (2-core Xeon, ``python -m bench.perf.sampler``; B = 1, N = 5, per-axis mode with a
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
