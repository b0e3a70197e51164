"""DDPM training objective and DDIM sampling coefficients (paper Sec. IV-A, eq. (1)).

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
    ``x_prev = sqrt(abar_prev) x0 + sqrt(1-abar_prev) eps`` (DDIM, Song et al. eq. 12)."""
    abar = np.asarray(abar, dtype=np.float64)
    k = abar.shape[0]
    ts = ddim_timesteps(k, steps)
    ratio = k // int(steps)
    a_t = abar[ts]
    prev = ts - ratio
    a_prev = np.where(prev >= 0, abar[np.maximum(prev, 0)], 1.0)
    c_x = np.sqrt(a_prev / a_t)
    c_eps = np.sqrt(1.0 - a_prev) - np.sqrt(a_prev) * np.sqrt(1.0 - a_t) / np.sqrt(a_t)
    return ts, c_x, c_eps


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
