"""Compositional classifier-free guidance (paper Sec. IV-B, eq. (2)).

Per-axis mode (the paper's), six conditioning variants per denoising step::

    eps_hat = eps(null, null) + w_s [eps(c, null) - eps(null, null)] + sum_i w_i [eps(c, s^(i)) - eps(c, null)]

where ``s^(i)`` keeps only axis i's real token (the embedding of the requested s_i, even when
s_i = 0).  Joint mode, three variants: ``eps_hat = eps_null + w_s (eps_S - eps_null) + w (eps_all - eps_S)``
with ``w = mean(style_weight)``.

Weight normalisation (``--w_normalize``): with the active axes ``A = {i : |s_i| > 1e-6}`` non-empty,
every ``w_i`` (inactive ones included) is multiplied by ``mean(w) / sum_{i in A} w_i``, so the active
weights sum to ``mean(w)`` (5 for one active axis, 2.5 each for two, 1.25 each for four); for the
neutral style (A empty) the weights are kept.  The inactive axes' deltas are still applied at the
scaled weight.

Both modes are linear in the variant estimates, ``eps_hat = sum_v coef_v eps_v``;
:func:`guidance_coefficients` returns ``coef [B, V]`` and the sampler evaluates all variants of a
step in one batched forward pass.  A variant whose coefficient is exactly zero for every scene (the
unconditional one when ``w_s = 1``) is skipped: the result is identical and one forward in six is
saved.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from planners.base import STYLE_AXES, validate_style

MODES = ("per_axis", "joint")
CFG_MODES = ("union", "joint")  # how a checkpoint was trained
ACTIVE_EPS = 1e-6


@dataclass(frozen=True)
class Variant:
    """One conditioning pattern: scene kept or dropped, and which style tokens are real."""

    name: str
    scene: bool
    style: tuple  # four bools (prox, pass, yield, group)


NULL = Variant("null", False, (False,) * 4)
SCENE = Variant("scene", True, (False,) * 4)
AXES = tuple(Variant(f"scene+{a}", True, tuple(j == i for j in range(4))) for i, a in enumerate(STYLE_AXES))
FULL = Variant("full", True, (True,) * 4)

#: Variant order of each inference mode (the columns of :func:`guidance_coefficients`).
VARIANTS = {"per_axis": (NULL, SCENE) + AXES, "joint": (NULL, SCENE, FULL)}


def check_mode(mode: str, trained_cfg_mode: str, source: str = "checkpoint") -> None:
    """A union-trained model supports both modes; a joint-trained one only ``joint``."""
    if mode not in MODES:
        raise ValueError(f"mode = {mode!r}; allowed: {list(MODES)}")
    if trained_cfg_mode not in CFG_MODES:
        raise ValueError(f"{source}: cfg_mode = {trained_cfg_mode!r} is unknown; allowed: {list(CFG_MODES)}")
    if mode == "per_axis" and trained_cfg_mode == "joint":
        raise ValueError(f"{source} was trained with cfg_mode='joint' (no scene + single-axis masks), so it cannot "
                         f"be queried with mode='per_axis'; use mode='joint', or a checkpoint trained with "
                         f"cfg_mode='union'")


def _style_weights(style_weight, batch: int) -> np.ndarray:
    w = np.asarray(style_weight, dtype=np.float64)
    if w.ndim == 0:
        w = np.full(4, float(w))
    if w.shape == (4,):
        w = np.broadcast_to(w, (batch, 4))
    if w.shape != (batch, 4):
        raise ValueError(f"style_weight: expected a scalar, 4 values or [B, 4] = [{batch}, 4], got shape {w.shape}")
    if not np.all(np.isfinite(w)):
        raise ValueError(f"style_weight has a non-finite value: {w}")
    return np.array(w)


def validate_styles(style, batch: int | None = None) -> np.ndarray:
    """``[B, 4]`` styles, each row checked by :func:`planners.base.validate_style`."""
    arr = np.asarray(style, dtype=np.float64)
    if arr.ndim == 1:
        arr = arr[None]
    if arr.ndim != 2:
        raise ValueError(f"style: expected shape [B, 4], got {arr.shape}")
    if batch is not None and arr.shape[0] != batch:
        raise ValueError(f"style: expected {batch} rows (one per scene), got {arr.shape[0]}")
    return np.stack([validate_style(row, name=f"style[{b}]") for b, row in enumerate(arr)])


def axis_weights(style: np.ndarray, style_weight=5.0, normalize: bool = True) -> np.ndarray:
    """Per-axis weights ``w [B, 4]`` with the ``--w_normalize`` rule (module docstring)."""
    style = np.asarray(style, dtype=np.float64)
    w = _style_weights(style_weight, style.shape[0])
    if normalize:
        active = np.abs(style) > ACTIVE_EPS
        active_sum = np.where(active, w, 0.0).sum(1)
        has_active = active.any(1)
        if np.any(has_active & (np.abs(active_sum) < 1e-12)):
            raise ValueError("style_weight: the active axes' weights sum to 0, so they cannot be normalised")
        scale = np.where(has_active, w.mean(1) / np.where(has_active, active_sum, 1.0), 1.0)
        w = w * scale[:, None]
    return w


def guidance_coefficients(mode: str, style, scene_weight: float = 1.0, style_weight=5.0,
                          normalize: bool = True) -> np.ndarray:
    """``coef [B, V]`` with ``eps_hat = sum_v coef[:, v] eps_v`` over ``VARIANTS[mode]`` (eq. (2)).

    per_axis: ``coef = [1 - w_s, w_s - sum_i w_i, w_1, .., w_4]``;
    joint: ``coef = [1 - w_s, w_s - w, w]`` with ``w = mean(style_weight)``.
    """
    if mode not in MODES:
        raise ValueError(f"mode = {mode!r}; allowed: {list(MODES)}")
    style = np.asarray(style, dtype=np.float64)
    w_s = float(scene_weight)
    if not np.isfinite(w_s):
        raise ValueError(f"scene_weight = {scene_weight!r}; allowed: a finite number")
    b = style.shape[0]
    if mode == "per_axis":
        w = axis_weights(style, style_weight, normalize)
        return np.concatenate([np.full((b, 1), 1.0 - w_s), (w_s - w.sum(1))[:, None], w], axis=1)
    w = _style_weights(style_weight, b).mean(1)
    return np.stack([np.full(b, 1.0 - w_s), w_s - w, w], axis=1)


def combine(eps_variants, coef):
    """``eps_hat [B, ...]`` from ``eps_variants [B, V, ...]`` and ``coef [B, V]`` (numpy or torch)."""
    shape = coef.shape + (1,) * (eps_variants.ndim - 2)
    return (eps_variants * coef.reshape(shape)).sum(1)


def combine_eq2(eps_null, eps_scene, eps_axes, scene_weight, weights):
    """Eq. (2) written out term by term (reference for the tests): ``eps_axes`` is a list of the four
    ``eps(c, s^(i))`` and ``weights`` the four ``w_i``."""
    out = eps_null + scene_weight * (eps_scene - eps_null)
    for w_i, eps_i in zip(weights, eps_axes):
        out = out + w_i * (eps_i - eps_scene)
    return out


def used_variants(coef: np.ndarray) -> np.ndarray:
    """Indices of the variants whose coefficient is non-zero for some scene (the others are skipped)."""
    return np.flatnonzero(np.any(np.asarray(coef) != 0.0, axis=0))
