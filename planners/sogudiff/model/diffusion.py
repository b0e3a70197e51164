"""DDPM training objective and the sampler's step coefficients (paper Sec. IV-A, eq. (1)).

* Training: K = 100 steps, cosine schedule (diffusers ``squaredcos_cap_v2``, beta capped at 0.999),
  epsilon prediction, no sample clipping; ``L = E_{k, tau^0, eps} || eps - eps_theta(tau^k, k, c, s) ||^2``
  with ``tau^k = sqrt(abar_k) tau^0 + sqrt(1 - abar_k) eps`` and k ~ U{0..K-1}.
* Inference: DDIM with 20 steps, diffusers defaults: ``leading`` spacing (timesteps 95, 90, ..., 0),
  eta = 0, ``set_alpha_to_one = True``, ``clip_sample = False``.

The schedule itself (``alphas_cumprod``) comes from diffusers' :class:`DDPMScheduler`; it is stored in
the checkpoint, so sampling needs no diffusers import.  A deterministic DDIM step is affine in the
sample and the noise estimate, ``x_prev = c_x x + c_eps eps``; :func:`ddim_coefficients` precomputes
``(c_x, c_eps)`` per step for the fused sampler (checked against :class:`DDIMScheduler.step` in the
tests).

A faster sampler (:func:`sampler_schedule`, ``solver = "dpmpp_2m"``) takes fewer, larger steps with the
second-order multistep DPM-Solver++ (Lu et al. 2022, "DPM-Solver++", Sec. 4, the 2M update), made for
guided sampling.  Its update is the DDIM step plus a correction along the change of the data prediction
``d_k = (x_k - sigma_k eps_k) / alpha_k`` since the previous step::

    x_{k+1} = c_x[k] x_k + c_eps[k] eps_k + c_d[k] (d_k - d_{k-1}),   c_d[k] = alpha_{k+1} (1 - e^{-h_k}) / (2 r_k)

with ``lambda = log(alpha / sigma)``, ``h_k = lambda_{k+1} - lambda_k`` and ``r_k = h_{k-1} / h_k``;
the first step (no previous prediction) and the last (to sigma = 0) are first order (``c_d = 0``), as
in diffusers' ``DPMSolverMultistepScheduler`` with ``final_sigmas_type = "zero"``.  With ``c_d = 0`` the
update is DDIM's exactly, so one kernel runs both.  The ``matched`` spacing starts at the paper
sampler's first timestep (95 of 100) and spreads the steps evenly down to 0, so that the same initial
noise is read at the same noise level and a few-step sampler approximates the paper sampler's path.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import torch

BETA_SCHEDULES = ("squaredcos_cap_v2", "linear", "scaled_linear")


@dataclass(frozen=True)
class DiffusionConfig:
    num_train_timesteps: int = 100
    beta_schedule: str = "squaredcos_cap_v2"

    def __post_init__(self):
        if int(self.num_train_timesteps) < 2:
            raise ValueError(f"num_train_timesteps = {self.num_train_timesteps!r}; allowed: an integer >= 2")
        if self.beta_schedule not in BETA_SCHEDULES:
            raise ValueError(f"beta_schedule = {self.beta_schedule!r}; allowed: {list(BETA_SCHEDULES)}")


def train_scheduler(cfg: DiffusionConfig = DiffusionConfig()):
    """diffusers' DDPMScheduler with the paper's settings (epsilon prediction, no clipping)."""
    from diffusers import DDPMScheduler

    return DDPMScheduler(num_train_timesteps=int(cfg.num_train_timesteps), beta_schedule=cfg.beta_schedule,
                         prediction_type="epsilon", clip_sample=False)


def ddim_scheduler(cfg: DiffusionConfig = DiffusionConfig()):
    """diffusers' DDIMScheduler with the paper's settings (leading spacing, set_alpha_to_one, eta 0)."""
    from diffusers import DDIMScheduler

    return DDIMScheduler(num_train_timesteps=int(cfg.num_train_timesteps), beta_schedule=cfg.beta_schedule,
                         prediction_type="epsilon", clip_sample=False, set_alpha_to_one=True, steps_offset=0,
                         timestep_spacing="leading")


def alphas_cumprod(cfg: DiffusionConfig = DiffusionConfig()) -> np.ndarray:
    """abar_k for k = 0..K-1 (float64), taken from diffusers' DDPMScheduler."""
    return train_scheduler(cfg).alphas_cumprod.double().numpy()


def ddim_timesteps(num_train_timesteps: int, steps: int) -> np.ndarray:
    """diffusers' ``leading`` spacing with steps_offset 0: ``[(steps-1)*r, ..., r, 0]`` with r = K // steps."""
    if not 1 <= int(steps) <= int(num_train_timesteps):
        raise ValueError(f"ddim_steps = {steps!r}; allowed: 1..{num_train_timesteps}")
    ratio = int(num_train_timesteps) // int(steps)
    return (np.arange(int(steps)) * ratio)[::-1].astype(np.int64)


def ddim_coefficients(abar: np.ndarray, steps: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Per DDIM step (eta = 0, set_alpha_to_one): timesteps ``t_j`` and ``(c_x, c_eps)`` with
    ``x_prev = c_x x + c_eps eps``, where ``x0 = (x - sqrt(1-abar_t) eps) / sqrt(abar_t)`` and
    ``x_prev = sqrt(abar_prev) x0 + sqrt(1-abar_prev) eps`` (DDIM, Song et al. eq. 12); the paper's
    sampler of :func:`sampler_schedule`."""
    s = sampler_schedule(abar, steps)
    return s.timesteps, s.c_x, s.c_eps


SOLVERS = ("ddim", "dpmpp_2m")
SPACINGS = ("leading", "matched")


@dataclass(frozen=True)
class SamplerSchedule:
    """Per-step coefficients of the sampler's update (module docstring), all ``[S]``: timesteps ``t_k``,
    ``c_x``, ``c_eps``, ``c_d`` (zero for DDIM) and ``alpha_k = sqrt(abar_t)``, ``sigma_k = sqrt(1 - abar_t)``
    (for the data prediction ``d_k``)."""

    timesteps: np.ndarray
    c_x: np.ndarray
    c_eps: np.ndarray
    c_d: np.ndarray
    alpha: np.ndarray
    sigma: np.ndarray

    @property
    def multistep(self) -> bool:
        """True when some step uses the previous data prediction (``c_d != 0``)."""
        return bool(np.any(self.c_d != 0.0))


def sampler_timesteps(num_train_timesteps: int, steps: int, spacing: str = "leading",
                      reference_steps: int = 20) -> np.ndarray:
    """``leading``: :func:`ddim_timesteps`; ``matched``: ``steps`` timesteps evenly from the first timestep of
    the ``reference_steps``-step leading grid down to 0 (rounded; ``[95, 84, ..., 0]`` for 10 of 100)."""
    if spacing not in SPACINGS:
        raise ValueError(f"timestep_spacing = {spacing!r}; allowed: {list(SPACINGS)}")
    if spacing == "leading":
        return ddim_timesteps(num_train_timesteps, steps)
    first = int(ddim_timesteps(num_train_timesteps, reference_steps)[0])
    if not 1 <= int(steps) <= first + 1:
        raise ValueError(f"ddim_steps = {steps!r}; allowed with the matched spacing: 1..{first + 1}")
    if int(steps) == 1:
        return np.array([first], dtype=np.int64)
    return np.round(np.linspace(first, 0, int(steps))).astype(np.int64)


def sampler_schedule(abar: np.ndarray, steps: int, solver: str = "ddim", spacing: str = "leading") -> SamplerSchedule:
    """Coefficients of ``steps`` sampler steps (module docstring); ``solver = ddim, spacing = leading`` is
    the paper's sampler (:func:`ddim_coefficients`)."""
    if solver not in SOLVERS:
        raise ValueError(f"solver = {solver!r}; allowed: {list(SOLVERS)}")
    abar = np.asarray(abar, dtype=np.float64)
    ts = sampler_timesteps(abar.shape[0], steps, spacing)
    a_t = abar[ts]
    if spacing == "leading":
        prev = ts - abar.shape[0] // int(steps)
        a_prev = np.where(prev >= 0, abar[np.maximum(prev, 0)], 1.0)
    else:
        a_prev = np.append(a_t[1:], 1.0)  # the last step goes to the clean sample (set_alpha_to_one)
    c_x = np.sqrt(a_prev / a_t)
    c_eps = np.sqrt(1.0 - a_prev) - np.sqrt(a_prev) * np.sqrt(1.0 - a_t) / np.sqrt(a_t)
    c_d = np.zeros_like(c_x)
    if solver == "dpmpp_2m":
        lam = 0.5 * (np.log(a_t) - np.log1p(-a_t))  # lambda_k = log(alpha_k / sigma_k)
        lam_next = 0.5 * (np.log(a_prev[:-1]) - np.log1p(-a_prev[:-1]))
        h = lam_next - lam[:-1]  # h_k of the steps into a noisy level (all but the last)
        for k in range(1, len(ts) - 1):
            r = h[k - 1] / h[k]
            c_d[k] = np.sqrt(a_prev[k]) * (1.0 - np.exp(-h[k])) / (2.0 * r)
    return SamplerSchedule(timesteps=ts, c_x=c_x, c_eps=c_eps, c_d=c_d, alpha=np.sqrt(a_t), sigma=np.sqrt(1.0 - a_t))


def q_sample(x0: torch.Tensor, t: torch.Tensor, noise: torch.Tensor, abar: torch.Tensor) -> torch.Tensor:
    """Forward process ``tau^k = sqrt(abar_k) tau^0 + sqrt(1 - abar_k) eps`` (= DDPMScheduler.add_noise)."""
    a = abar.to(device=x0.device, dtype=x0.dtype)[t].view(-1, *([1] * (x0.dim() - 1)))
    return a.sqrt() * x0 + (1.0 - a).sqrt() * noise


def denoising_loss(model, x0: torch.Tensor, cond: dict, style, scene_keep, style_keep, abar: torch.Tensor,
                   generator: torch.Generator | None = None, t: torch.Tensor | None = None,
                   noise: torch.Tensor | None = None, reduce: bool = True) -> torch.Tensor:
    """Eq. (1): MSE between the true and predicted noise on the normalised trajectory ``x0 [B, 2, 32]``.

    ``t`` (default U{0..K-1}) and ``noise`` (default N(0, I)) can be fixed for a reproducible
    validation loss; ``reduce=False`` returns the per-sample loss ``[B]``.
    """
    b = x0.shape[0]
    if t is None:
        t = torch.randint(0, abar.shape[0], (b,), device=x0.device, generator=generator)
    if noise is None:
        noise = torch.randn(x0.shape, device=x0.device, dtype=x0.dtype, generator=generator)
    eps = model(q_sample(x0, t, noise, abar), t, cond, style, scene_keep, style_keep)
    per_sample = (eps - noise).pow(2).flatten(1).mean(1)
    return per_sample.mean() if reduce else per_sample
