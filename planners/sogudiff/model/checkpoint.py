"""The SoGuDiff checkpoint format: what a checkpoint holds, its atomic write and its checked load.

A checkpoint is a ``torch.save`` of plain containers and tensors (loadable with ``weights_only``): the EMA
weights, the model config, the normalisation statistics, the guidance training mode, the DDPM schedule and
the code version that wrote it; :func:`load_checkpoint` refuses a file written by another model code
version or whose weights do not fit the model its config builds, and says what to do.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Optional

import torch

from planners.sogudiff.model.network import MODEL_CODE_VERSION, ModelConfig, SoGuDiffModel

CHECKPOINT_FORMAT = "sogudiff-checkpoint"
CFG_MODES = ("union", "joint")


def code_version() -> dict:
    """What wrote a checkpoint: the model code version (must match to load) and the git commit (informational)."""
    import subprocess
    from pathlib import Path

    commit = None
    try:
        out = subprocess.run(["git", "rev-parse", "--short", "HEAD"], cwd=Path(__file__).resolve().parent,
                             capture_output=True, text=True, timeout=5)
        commit = out.stdout.strip() or None
    except (OSError, subprocess.SubprocessError):
        pass
    return {"model_code_version": MODEL_CODE_VERSION, "git_commit": commit, "torch": str(torch.__version__)}


@dataclass
class SoGuDiffCheckpoint:
    """A loaded checkpoint: the model (EMA weights, eval mode) and everything needed to sample from it."""

    model: SoGuDiffModel
    config: ModelConfig
    norm_stats: "object"  # planners.sogudiff.data.dataset.NormStats
    cfg_mode: str  # "union" (per_axis and joint guidance) or "joint" (joint guidance only)
    alphas_cumprod: "object"  # numpy [K] float64 (the DDPM schedule)
    step: int = 0
    meta: dict = field(default_factory=dict)
    path: Optional[str] = None


def checkpoint_dict(ema_state: dict, cfg: ModelConfig, norm_stats, cfg_mode: str, alphas_cumprod, step: int,
                    diffusion: Optional[dict] = None, train_config: Optional[dict] = None,
                    training_state: Optional[dict] = None) -> dict:
    """The on-disk layout (``torch.save`` of plain containers and tensors, loadable with weights_only)."""
    if cfg_mode not in CFG_MODES:
        raise ValueError(f"cfg_mode = {cfg_mode!r}; allowed: {list(CFG_MODES)}")
    out = {
        "format": CHECKPOINT_FORMAT,
        "code_version": code_version(),
        "model_config": cfg.to_dict(),
        "cfg_mode": cfg_mode,
        "norm_stats": norm_stats.to_dict(),
        "diffusion": {**(diffusion or {}), "alphas_cumprod": torch.as_tensor(alphas_cumprod, dtype=torch.float64)},
        "step": int(step),
        "train_config": train_config or {},
        "ema": {k: v.detach().cpu().clone() for k, v in ema_state.items()},
    }
    if training_state is not None:
        out["training_state"] = training_state
    return out


def save_checkpoint(obj: dict, path) -> None:
    """Atomic write (temporary file + rename), so an interrupted save never leaves a broken checkpoint."""
    import os
    from pathlib import Path

    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(path.name + ".tmp")
    torch.save(obj, tmp)
    os.replace(tmp, path)


def read_checkpoint_dict(path) -> dict:
    """``torch.load`` with the format checks of :func:`load_checkpoint` (no model built)."""
    from pathlib import Path

    path = Path(path)
    if not path.is_file():
        raise FileNotFoundError(f"SoGuDiff checkpoint not found: {str(path)!r}; train one with "
                                f"`python -m planners.sogudiff.train data_dir=...` or pass an existing .pt file")
    try:
        obj = torch.load(path, map_location="cpu", weights_only=True)
    except Exception as err:  # unpickling errors of all kinds
        raise ValueError(f"{path}: not a readable SoGuDiff checkpoint ({type(err).__name__}: {err})") from err
    if not isinstance(obj, dict) or obj.get("format") != CHECKPOINT_FORMAT:
        tag = obj.get("format") if isinstance(obj, dict) else None
        raise ValueError(f"{path}: not a SoGuDiff checkpoint (format tag {tag!r}, expected {CHECKPOINT_FORMAT!r})")
    version = obj.get("code_version", {}).get("model_code_version")
    if version != MODEL_CODE_VERSION:
        raise ValueError(f"{path} was written by model code version {version!r}, but this code is version "
                         f"{MODEL_CODE_VERSION}; retrain the model with this code, or use the code version that "
                         f"wrote it (git commit {obj.get('code_version', {}).get('git_commit')!r})")
    return obj


def load_checkpoint(path, device="cpu") -> SoGuDiffCheckpoint:
    """Load a checkpoint's EMA weights into a fresh model (eval mode).

    Raises ``FileNotFoundError`` for a missing file and ``ValueError`` for a file that is not a
    SoGuDiff checkpoint, was written by another model code version, or whose config does not match
    this code (unknown keys, missing or mis-shaped weights); the message says which and what to do.
    """
    import numpy as np

    from planners.sogudiff.data.dataset import NormStats

    obj = read_checkpoint_dict(path)
    try:
        cfg = ModelConfig.from_dict(obj["model_config"])
    except (ValueError, TypeError, KeyError) as err:
        raise ValueError(f"{path}: its model_config does not match this code ({err}); retrain the model or use the "
                         f"code version that wrote it") from err
    model = SoGuDiffModel(cfg)
    state = obj.get("ema")
    if not isinstance(state, dict):
        raise ValueError(f"{path}: no 'ema' weights in the checkpoint")
    own = model.state_dict()
    missing = sorted(set(own) - set(state))
    unexpected = sorted(set(state) - set(own))
    wrong = sorted(k for k in set(own) & set(state) if tuple(own[k].shape) != tuple(state[k].shape))
    if missing or unexpected or wrong:
        raise ValueError(f"{path}: its weights do not match the model its config builds with this code "
                         f"(missing {missing[:4]}, unexpected {unexpected[:4]}, wrong shape {wrong[:4]}); retrain "
                         f"the model, or use the code version that wrote it")
    model.load_state_dict(state)
    model.to(device).eval()
    cfg_mode = obj.get("cfg_mode")
    if cfg_mode not in CFG_MODES:
        raise ValueError(f"{path}: cfg_mode = {cfg_mode!r}; allowed: {list(CFG_MODES)}")
    abar = np.asarray(obj["diffusion"]["alphas_cumprod"].numpy(), dtype=np.float64)
    meta = {k: obj[k] for k in ("code_version", "train_config", "diffusion") if k in obj}
    return SoGuDiffCheckpoint(model=model, config=cfg, norm_stats=NormStats.from_dict(obj["norm_stats"]),
                              cfg_mode=cfg_mode, alphas_cumprod=abar, step=int(obj.get("step", 0)), meta=meta,
                              path=str(path))
