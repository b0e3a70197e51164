"""Training of the SoGuDiff noise network (paper Sec. IV-A).  A Hydra app::

    python -m planners.sogudiff.train data_dir=data/demos/single_axis steps=200000
    python -m planners.sogudiff.train data_dir=... sogudiff_model=paper device=cuda batch_size=128
    python -m planners.sogudiff.train data_dir=data/demos/joint cfg_mode=joint      # the joint-label ablation
    python -m planners.sogudiff.train 'data_dir=[data/demos/single_axis,data/demos/pass_encounters]'  # several folders

* Objective: eq. (1), DDPM with K = 100 cosine steps, epsilon prediction (:mod:`.diffusion`).
* Structured conditioning dropout: one categorical draw per sample over exactly the masks queried
  at inference (:mod:`.guidance`): ``union`` = null 0.10, scene only 0.10, scene + axis i 0.05 each,
  full 0.60; ``joint`` = null 0.10, scene only 0.10, full 0.80.
* AdamW (lr 2e-4, weight decay 1e-4), linear warm-up then cosine decay to ``lr_min``, gradient
  clipping at global norm 1.0, EMA weights (decay 0.995, copied exactly during the first
  ``ema_start`` steps).
* Every ``val_every`` steps: the EMA model's validation loss per mask on fixed batches (fixed steps
  and noise, so the numbers are comparable across time) and their mask-probability-weighted mean.
* Every ``save_every`` steps and at the end: ``last.pt`` (resumable: model, EMA, optimiser, LR
  schedule, sampler position, RNG states) and ``ema.pt`` (EMA weights only, what ships).  Both carry
  the model config, the normalisation statistics and the code version; ``resume=true`` continues
  from ``last.pt`` (a different model config or cfg_mode in the same ``out_dir`` is refused).
* Optional scene weighting (``sensitive_scene_weight`` > 1, off by default): every demonstration of a
  style-sensitive scene (:meth:`DemoDataset.style_sensitive_scenes`) is repeated that often per
  epoch; per scene, so the conditionals of the data are unchanged (the shipped checkpoint uses 4).
* Logs: ``train_log.csv`` and ``val_log.csv`` in ``out_dir``; a tqdm progress bar.
"""

from __future__ import annotations

import copy
import csv
import math
import sys
import time
from pathlib import Path
from typing import Optional

import numpy as np
import torch
from omegaconf import DictConfig, OmegaConf

from planners.apps import print_summary, run_app
from planners.sogudiff.data.dataset import DemoDataset, EpochSampler, NormStats
from planners.sogudiff.conditioning import ARMS_FOR_CFG_MODE
from planners.sogudiff.model.diffusion import DiffusionConfig, alphas_cumprod, denoising_loss
from planners.sogudiff.model.guidance import FULL, NULL, SCENE, AXES
from planners.sogudiff.model.network import ModelConfig, SoGuDiffModel, count_parameters
from planners.sogudiff.model.checkpoint import checkpoint_dict, read_checkpoint_dict, save_checkpoint

#: Mask categories of the structured dropout, in a fixed order (columns of the validation log).
MASKS = (NULL, SCENE) + AXES + (FULL,)
MASK_NAMES = tuple(m.name for m in MASKS)


def mask_probabilities(cfg_mode: str, dropout: dict) -> np.ndarray:
    """Probabilities over :data:`MASKS` for a training mode."""
    if cfg_mode == "union":
        p = [dropout["null"], dropout["scene"]] + [dropout["axis"]] * 4 + [dropout["full"]]
    elif cfg_mode == "joint":
        p = [dropout["null"], dropout["scene"]] + [0.0] * 4 + [dropout["full"]]
    else:
        raise ValueError(f"cfg_mode = {cfg_mode!r}; allowed: ['union', 'joint']")
    p = np.asarray(p, dtype=np.float64)
    if np.any(p < 0) or abs(p.sum() - 1.0) > 1e-6:
        raise ValueError(f"dropout probabilities for cfg_mode={cfg_mode!r} must be >= 0 and sum to 1, got "
                         f"{dict(zip(MASK_NAMES, p.round(4)))} (sum {p.sum():.4f})")
    return p


def draw_masks(batch: int, probs: np.ndarray, generator: torch.Generator) -> tuple[torch.Tensor, torch.Tensor]:
    """One categorical draw per sample -> ``scene_keep [B]``, ``style_keep [B, 4]``."""
    cat = torch.multinomial(torch.as_tensor(probs, dtype=torch.float32), batch, replacement=True, generator=generator)
    return mask_tensors(cat)


def mask_tensors(cat: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
    scene = torch.tensor([m.scene for m in MASKS], dtype=torch.bool)
    style = torch.tensor([m.style for m in MASKS], dtype=torch.bool)
    return scene[cat], style[cat]


def lr_factor(step: int, warmup: int, total: int, lr: float, lr_min: float) -> float:
    """Linear warm-up over ``warmup`` steps, then cosine decay from ``lr`` to ``lr_min`` at ``total``."""
    if warmup > 0 and step < warmup:
        return (step + 1) / warmup
    span = max(total - warmup, 1)
    progress = min(max(step - warmup, 0) / span, 1.0)
    return (lr_min + 0.5 * (lr - lr_min) * (1.0 + math.cos(math.pi * progress))) / lr


def resolve_device(name: str) -> torch.device:
    if name == "auto":
        return torch.device("cuda" if torch.cuda.is_available() else "cpu")
    dev = torch.device(name)
    if dev.type == "cuda" and not torch.cuda.is_available():
        raise ValueError(f"device = {name!r} but CUDA is not available; use device=cpu or device=auto")
    return dev


class EMA:
    """Exponential moving average of the weights; an exact copy during the first ``start`` steps."""

    def __init__(self, model: torch.nn.Module, decay: float, start: int):
        if not 0.0 <= decay < 1.0:
            raise ValueError(f"ema_decay = {decay!r}; allowed: [0, 1)")
        self.model = copy.deepcopy(model).eval()
        for p in self.model.parameters():
            p.requires_grad_(False)
        self.decay, self.start = float(decay), int(start)

    @torch.no_grad()
    def update(self, model: torch.nn.Module, step: int) -> None:
        ema_p = list(self.model.parameters())
        p = [q.detach() for q in model.parameters()]
        if step < self.start:
            torch._foreach_copy_(ema_p, p)
        else:
            torch._foreach_lerp_(ema_p, p, 1.0 - self.decay)


class Trainer:
    """Builds everything from a config; :meth:`run` trains (resuming when asked)."""

    def __init__(self, cfg: DictConfig):
        self.cfg = cfg
        self._check_config(cfg)
        self.device = resolve_device(str(cfg.device))
        if self.device.type == "cpu":
            torch.set_num_threads(int(cfg.threads))
        self.out_dir = Path(cfg.out_dir)
        self.model_cfg = ModelConfig.from_dict(OmegaConf.to_container(cfg.sogudiff_model, resolve=True))
        self.diffusion = DiffusionConfig(int(cfg.diffusion.num_train_timesteps), str(cfg.diffusion.beta_schedule))
        self.abar_np = alphas_cumprod(self.diffusion)
        self.abar = torch.as_tensor(self.abar_np, dtype=torch.float32, device=self.device)
        self.cfg_mode = str(cfg.cfg_mode)
        self.probs = mask_probabilities(self.cfg_mode, OmegaConf.to_container(cfg.dropout[self.cfg_mode]))
        arms = ARMS_FOR_CFG_MODE[self.cfg_mode] if cfg.arms == "auto" else list(cfg.arms)
        self.data = DemoDataset(cfg.data_dir, arms=arms)  # one folder or a list of them
        self.train_idx, self.val_idx = self.data.split(float(cfg.val_fraction), int(cfg.val_max), int(cfg.split_seed))
        if len(self.train_idx) < int(cfg.batch_size):
            raise ValueError(f"batch_size = {cfg.batch_size} exceeds the {len(self.train_idx)} training demonstrations "
                             f"in {cfg.data_dir}")
        self.step = 0
        self.generator = torch.Generator().manual_seed(int(cfg.seed))
        torch.manual_seed(int(cfg.seed))
        last = self.out_dir / "last.pt"
        resume_state = None
        if bool(cfg.resume) and last.exists():
            resume_state = self._load_resume(last)
            self.stats = NormStats.from_dict(resume_state["norm_stats"])
        else:
            self.stats = self.data.norm_stats(self.train_idx, int(cfg.norm_samples), int(cfg.seed))
        self.model = SoGuDiffModel(self.model_cfg).to(self.device)
        self.ema = EMA(self.model, float(cfg.ema_decay), int(cfg.ema_start))
        self.optimizer = torch.optim.AdamW(self.model.parameters(), lr=float(cfg.lr),
                                           weight_decay=float(cfg.weight_decay))
        self.scheduler = torch.optim.lr_scheduler.LambdaLR(
            self.optimizer, lambda s: lr_factor(s, int(cfg.warmup_steps), int(cfg.steps), float(cfg.lr),
                                                float(cfg.lr_min)))
        self.epoch_idx = self._weighted_indices(cfg)
        self.sampler = EpochSampler(self.epoch_idx, int(cfg.batch_size), int(cfg.seed))
        if resume_state is not None:
            self._restore(resume_state)
        self.val_set = self._validation_set()

    def _weighted_indices(self, cfg: DictConfig) -> np.ndarray:
        """Training indices of one epoch: every demonstration of a style-sensitive scene
        (:meth:`DemoDataset.style_sensitive_scenes`) repeated ``sensitive_scene_weight`` times."""
        weight = int(cfg.get("sensitive_scene_weight", 1))
        if weight == 1:
            return self.train_idx
        sensitive = self.data.style_sensitive_scenes(float(cfg.get("sensitivity_threshold", 0.2)))
        reps = np.where(sensitive[self.train_idx], weight, 1)
        n_scenes = len(np.unique(self.data.arrays["scene_id"][self.train_idx[sensitive[self.train_idx]]]))
        print(f"[train] style-sensitive scenes: {n_scenes} of "
              f"{len(np.unique(self.data.arrays['scene_id'][self.train_idx]))} training scenes "
              f"({int(sensitive[self.train_idx].sum())} demonstrations), weight {weight}", file=sys.stderr)
        return np.repeat(self.train_idx, reps)

    # -- config and resume ----------------------------------------------------------------------------
    @staticmethod
    def _check_config(cfg: DictConfig) -> None:
        if cfg.get("data_dir") in (None, "???") or OmegaConf.is_missing(cfg, "data_dir"):
            raise ValueError("data_dir is required: python -m planners.sogudiff.train data_dir=<demonstration folder>")
        positive = ("steps", "batch_size", "val_every", "save_every", "log_every", "val_batches", "threads",
                    "sensitive_scene_weight")
        for key in positive:
            if int(cfg[key]) < 1:
                raise ValueError(f"{key} = {cfg[key]!r}; allowed: an integer >= 1")
        for key in ("lr", "lr_min"):
            if not float(cfg[key]) > 0:
                raise ValueError(f"{key} = {cfg[key]!r}; allowed: > 0")
        if float(cfg.lr_min) > float(cfg.lr):
            raise ValueError(f"lr_min = {cfg.lr_min} exceeds lr = {cfg.lr}")
        if not float(cfg.grad_clip) > 0:
            raise ValueError(f"grad_clip = {cfg.grad_clip!r}; allowed: > 0")
        if str(cfg.cfg_mode) not in ARMS_FOR_CFG_MODE:
            raise ValueError(f"cfg_mode = {cfg.cfg_mode!r}; allowed: {list(ARMS_FOR_CFG_MODE)}")

    def _load_resume(self, path: Path) -> dict:
        obj = read_checkpoint_dict(path)
        if "training_state" not in obj:
            raise ValueError(f"{path} holds no training state (an EMA-only checkpoint); use resume=false or another "
                             f"out_dir")
        if obj["model_config"] != self.model_cfg.to_dict():
            diff = sorted(k for k in set(obj["model_config"]) | set(self.model_cfg.to_dict())
                          if obj["model_config"].get(k) != self.model_cfg.to_dict().get(k))
            raise ValueError(f"{path} was trained with a different model config (keys {diff}); use another out_dir, "
                             f"the same sogudiff_model settings, or resume=false to start over")
        if obj["cfg_mode"] != self.cfg_mode:
            raise ValueError(f"{path} was trained with cfg_mode={obj['cfg_mode']!r}, this run asks for "
                             f"{self.cfg_mode!r}; use another out_dir or resume=false")
        return obj

    def _restore(self, obj: dict) -> None:
        ts = obj["training_state"]
        self.model.load_state_dict(ts["model"])
        self.ema.model.load_state_dict(obj["ema"])
        self.optimizer.load_state_dict(ts["optimizer"])
        self.scheduler.load_state_dict(ts["scheduler"])
        self.sampler = EpochSampler(self.epoch_idx, int(self.cfg.batch_size), int(self.cfg.seed),
                                    **ts["sampler"])
        self.generator.set_state(ts["generator"])
        self.step = int(obj["step"])
        print(f"[train] resumed from {self.out_dir / 'last.pt'} at step {self.step}", file=sys.stderr)

    # -- validation ------------------------------------------------------------------------------------
    def _validation_set(self) -> list:
        """Fixed validation batches with fixed steps and noise (seeded; the same after a resume)."""
        idx = self.val_idx if len(self.val_idx) else self.train_idx
        rng = np.random.default_rng(int(self.cfg.seed) + 1)
        bs = int(self.cfg.batch_size)
        n = min(int(self.cfg.val_batches) * bs, len(idx))
        pick = rng.permutation(idx)[:n]
        g = torch.Generator().manual_seed(int(self.cfg.seed) + 2)
        out = []
        for start in range(0, n, bs):
            batch = self.data.batch(pick[start:start + bs], self.stats, self.device)
            b = batch["x0"].shape[0]
            t = torch.randint(0, self.abar.shape[0], (b,), generator=g).to(self.device)
            noise = torch.randn(batch["x0"].shape, generator=g).to(self.device)
            out.append((batch, t, noise))
        return out

    @torch.no_grad()
    def validate(self, model: Optional[torch.nn.Module] = None) -> dict:
        """Mean validation loss per mask (and the mask-probability-weighted mean) of ``model`` (default EMA)."""
        model = self.ema.model if model is None else model
        model.eval()
        totals = np.zeros(len(MASKS))
        count = 0
        for batch, t, noise in self.val_set:
            b = batch["x0"].shape[0]
            for m in range(len(MASKS)):
                scene_keep, style_keep = mask_tensors(torch.full((b,), m, dtype=torch.long))
                loss = denoising_loss(model, batch["x0"], batch["cond"], batch["style"], scene_keep.to(self.device),
                                      style_keep.to(self.device), self.abar, t=t, noise=noise)
                totals[m] += float(loss) * b
            count += b
        per_mask = totals / max(count, 1)
        out = {f"val_{n}": float(v) for n, v in zip(MASK_NAMES, per_mask)}
        out["val_weighted"] = float((per_mask * self.probs).sum())
        return out

    # -- checkpoints -----------------------------------------------------------------------------------
    def _checkpoint(self, with_training_state: bool) -> dict:
        train_cfg = OmegaConf.to_container(self.cfg, resolve=True)
        ts = None
        if with_training_state:
            ts = {"model": self.model.state_dict(), "optimizer": self.optimizer.state_dict(),
                  "scheduler": self.scheduler.state_dict(), "sampler": self.sampler.state(),
                  "generator": self.generator.get_state()}
        return checkpoint_dict(self.ema.model.state_dict(), self.model_cfg, self.stats, self.cfg_mode, self.abar_np,
                               self.step, diffusion={"num_train_timesteps": self.diffusion.num_train_timesteps,
                                                     "beta_schedule": self.diffusion.beta_schedule},
                               train_config=train_cfg, training_state=ts)

    def save(self) -> None:
        save_checkpoint(self._checkpoint(True), self.out_dir / "last.pt")
        save_checkpoint(self._checkpoint(False), self.out_dir / "ema.pt")

    # -- training ----------------------------------------------------------------------------------------
    def train_step(self) -> tuple[float, float]:
        self.model.train()
        idx = self.sampler.next()
        batch = self.data.batch(idx, self.stats, self.device)
        b = batch["x0"].shape[0]
        scene_keep, style_keep = draw_masks(b, self.probs, self.generator)
        t = torch.randint(0, self.abar.shape[0], (b,), generator=self.generator).to(self.device)
        noise = torch.randn(batch["x0"].shape, generator=self.generator).to(self.device)
        loss = denoising_loss(self.model, batch["x0"], batch["cond"], batch["style"], scene_keep.to(self.device),
                              style_keep.to(self.device), self.abar, t=t, noise=noise)
        self.optimizer.zero_grad(set_to_none=True)
        loss.backward()
        grad_norm = torch.nn.utils.clip_grad_norm_(self.model.parameters(), float(self.cfg.grad_clip))
        self.optimizer.step()
        self.scheduler.step()
        self.ema.update(self.model, self.step)
        self.step += 1
        return float(loss.detach()), float(grad_norm)

    def run(self) -> dict:
        cfg = self.cfg
        total = int(cfg.steps)
        self.out_dir.mkdir(parents=True, exist_ok=True)
        OmegaConf.save(cfg, self.out_dir / "config.yaml", resolve=True)
        train_log = _CsvLog(self.out_dir / "train_log.csv", ["step", "loss", "lr", "grad_norm", "steps_per_s",
                                                             "elapsed_s"])
        val_log = _CsvLog(self.out_dir / "val_log.csv", ["step", *[f"val_{n}" for n in MASK_NAMES], "val_weighted"])
        print(f"[train] {count_parameters(self.model) / 1e6:.3f} M parameters ({self.model_cfg.name}), "
              f"{len(self.train_idx)} train / {len(self.val_idx)} val demonstrations, cfg_mode={self.cfg_mode}, "
              f"device={self.device}", file=sys.stderr)
        if self.step == 0:
            val_log.write({"step": 0, **self.validate()})
        progress = None
        if bool(cfg.progress):
            from tqdm import tqdm

            progress = tqdm(total=total, initial=self.step, desc="train", unit="step", file=sys.stderr,
                            mininterval=1.0, dynamic_ncols=True)
        t0 = time.perf_counter()
        window_t, window_steps, losses, last = time.perf_counter(), 0, [], {}
        while self.step < total:
            loss, grad_norm = self.train_step()
            losses.append(loss)
            window_steps += 1
            if progress is not None:
                progress.update(1)
            if self.step % int(cfg.log_every) == 0 or self.step == total:
                now = time.perf_counter()
                rate = window_steps / max(now - window_t, 1e-9)
                row = {"step": self.step, "loss": float(np.mean(losses)), "lr": self.scheduler.get_last_lr()[0],
                       "grad_norm": grad_norm, "steps_per_s": rate, "elapsed_s": now - t0}
                train_log.write(row)
                if progress is not None:
                    progress.set_postfix(loss=f"{row['loss']:.4f}", lr=f"{row['lr']:.1e}")
                window_t, window_steps, losses = now, 0, []
                last = row
            if self.step % int(cfg.val_every) == 0 or self.step == total:
                val = self.validate()
                val_log.write({"step": self.step, **val})
                last = {**last, **val}
            if self.step % int(cfg.save_every) == 0 or self.step == total:
                self.save()
        if progress is not None:
            progress.close()
        if not (self.out_dir / "ema.pt").exists():
            self.save()
        return last


class _CsvLog:
    """Append-only CSV with a header (rows appended after a resume keep the same columns)."""

    def __init__(self, path: Path, columns: list[str]):
        self.path, self.columns = Path(path), columns
        if not self.path.exists():
            with self.path.open("w", newline="") as f:
                csv.writer(f).writerow(columns)

    def write(self, row: dict) -> None:
        with self.path.open("a", newline="") as f:
            csv.writer(f).writerow([_fmt(row.get(c, "")) for c in self.columns])


def _fmt(v):
    return f"{v:.6g}" if isinstance(v, float) else v


def train(cfg: DictConfig) -> dict:
    """Train from a composed config (the Hydra app's body; callable from Python and tests)."""
    return Trainer(cfg).run()


def app(cfg: DictConfig) -> None:
    """The Hydra task: train, then print the last logged row."""
    print_summary("train", "done", train(cfg))


def main():
    run_app(app, "train")


if __name__ == "__main__":
    main()
