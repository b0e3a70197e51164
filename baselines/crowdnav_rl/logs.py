"""Learning-curve files of a training run: append-only CSVs (a resume keeps the rows up to its saved
state), a PNG of the validation success and collision rates against environment steps, and TensorBoard
scalars through stable-baselines3's logger where the ``tensorboard`` package is installed."""

from __future__ import annotations

import csv
import math
from pathlib import Path
from typing import Optional, Sequence


def append_row(path: Path, row: dict, columns: Optional[Sequence[str]] = None) -> None:
    """Append ``row`` to the CSV ``path``; the header (``columns``, else the first row's keys) is written with
    the first row, and later rows fill the columns they have.  Without ``columns``, a row with a key the
    header lacks adds that column (the file is rewritten once, earlier rows leave it empty)."""
    new = not path.exists()
    if new:
        fields = list(columns) if columns is not None else list(row)
    else:
        with open(path, newline="") as f:
            fields = next(csv.reader(f))
        added = [k for k in row if k not in fields] if columns is None else []
        if added:
            rows = read_rows(path)
            fields += added
            tmp = path.with_suffix(".tmp")
            with open(tmp, "w", newline="") as f:
                w = csv.DictWriter(f, fieldnames=fields, restval="")
                w.writeheader()
                w.writerows(rows)
            tmp.replace(path)
    with open(path, "a", newline="") as f:
        w = csv.DictWriter(f, fieldnames=fields, restval="", extrasaction="ignore")
        if new:
            w.writeheader()
        w.writerow(row)


def read_rows(path: Path) -> list[dict]:
    if not path.exists():
        return []
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def drop_rows_after(path: Path, step: int) -> int:
    """Remove the rows of the CSV ``path`` logged after environment step ``step`` (a run resumed from a state
    saved at ``step`` computes them again, so keeping them would log those steps twice); rows without a
    ``step`` value stay.  Returns the number of rows removed."""
    if not path.exists():
        return 0
    with open(path, newline="") as f:
        reader = csv.DictReader(f)
        fields, rows = reader.fieldnames or [], list(reader)
    keep = [r for r in rows if not r.get("step") or float(r["step"]) <= step]
    if len(keep) < len(rows):
        tmp = path.with_suffix(".tmp")
        with open(tmp, "w", newline="") as f:
            w = csv.DictWriter(f, fieldnames=fields)
            w.writeheader()
            w.writerows(keep)
        tmp.replace(path)
    return len(rows) - len(keep)


def plot_validation(csv_path: Path, png_path: Path, title: str) -> None:
    """Validation SR and CR (``val_sr``, ``val_cr`` columns) against ``step``, as a PNG; the kept network (the
    last row with ``best`` = 1, which may be its score on a later validation set, a ``rescored`` row) is
    starred, and a dotted line marks each step where ``val_episodes`` changes."""
    every = read_rows(csv_path)
    rows = [r for r in every if r.get("rescored") != "1"]
    if not rows:
        return
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    steps = [float(r["step"]) / 1e6 for r in rows]
    fig, ax = plt.subplots(figsize=(5, 3.2), dpi=100)
    ax.plot(steps, [float(r["val_sr"]) for r in rows], "o-", label="success")
    ax.plot(steps, [float(r["val_cr"]) for r in rows], "s-", label="collision")
    kept = [r for r in every if r.get("best") == "1"]
    if kept:
        ax.plot(float(kept[-1]["step"]) / 1e6, float(kept[-1]["val_sr"]), "*", color="k", markersize=12,
                label="kept (best.pt)")
    for prev, (x, r) in zip(rows, list(zip(steps, rows))[1:]):
        if r.get("val_episodes") and r.get("val_episodes") != prev.get("val_episodes"):
            ax.axvline(x, color="grey", linestyle=":")
            ax.text(x, 0.02, f" {r['val_episodes']} scenes", color="grey", fontsize=7)
    ax.set_xlabel("environment steps (M)")
    ax.set_ylabel("rate on the validation scenes")
    ax.set_ylim(0, 1)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    ax.set_title(title)
    fig.tight_layout()
    fig.savefig(png_path)
    plt.close(fig)


class ScalarLogger:
    """TensorBoard scalars via ``stable_baselines3.common.logger`` when ``tensorboard`` is importable."""

    def __init__(self, folder: Path):
        self._logger = None
        try:
            import tensorboard  # noqa: F401
        except ImportError:
            return
        from stable_baselines3.common.logger import configure

        self._logger = configure(str(folder), ["tensorboard"])

    @property
    def active(self) -> bool:
        return self._logger is not None

    def record(self, values: dict, step: int, prefix: Optional[str] = None) -> None:
        if self._logger is None:
            return
        for k, v in values.items():
            if isinstance(v, (int, float)) and math.isfinite(float(v)):
                self._logger.record(f"{prefix}/{k}" if prefix else k, float(v))
        self._logger.dump(step)
