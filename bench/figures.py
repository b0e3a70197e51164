"""Closed-loop trajectory-distribution figures (paper Fig. 3 and Fig. 5).

    python -m bench.figures sweep results/fig_sweep       # one row per scene, one panel per style axis
    python -m bench.figures compose results/fig_compose   # one panel per scene, one colour per composed style

Both read the per-episode logs (``run.save_logs=true``) of a sweep directory and
overlay every robot path (all seeds) of each scene.  In the sweep figure the
colour runs from dark (style -1) to light (style +1) along the axis of the panel,
with neutral drawn in every panel.  Written as PNG and PDF.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from bench.report import save_figure  # noqa: E402
from envs.types import EpisodeLog  # noqa: E402
from planners.base import STYLE_AXES  # noqa: E402

CMAPS = {"prox": "Blues_r", "pass": "Greens_r", "yield": "Oranges_r", "group": "Purples_r"}


def _episodes(root) -> "pandas.DataFrame":  # noqa: F821
    from bench.report import load_results

    df = load_results(root)
    df = df[df["outcome"] != "error"]
    if df.empty:
        raise ValueError(f"no finished episodes under {root}")
    return df


def _log(row) -> EpisodeLog | None:
    from bench.report import episode_log_path

    path = episode_log_path(row)
    return EpisodeLog.load_npz(path) if path is not None and Path(path).exists() else None


def _draw_scene(ax, suite: str, index: int):
    from envs.render import draw_frame
    from envs.scenarios import get_scene

    scene = get_scene(suite, int(index))
    draw_frame(ax, scene, t=0, trail=False)
    return scene


def sweep_figure(root, out=None) -> list[Path]:
    """Rows = scenes, columns = style axes; each panel overlays the single-axis sweep of its axis."""
    df = _episodes(root)
    styles = df[[f"style_{a}" for a in STYLE_AXES]].fillna(0.0).to_numpy()
    scenes = sorted({(s, int(i)) for s, i in zip(df["suite"], df["index"])})
    fig, axes = plt.subplots(len(scenes), 4, figsize=(16, 3.6 * len(scenes)), squeeze=False)
    for r, (suite, index) in enumerate(scenes):
        for c, axis in enumerate(STYLE_AXES):
            ax = axes[r, c]
            _draw_scene(ax, suite, index)
            sel = (df["suite"] == suite).to_numpy() & (df["index"] == index).to_numpy()
            others = np.delete(styles, c, axis=1)
            single = sel & np.all(np.abs(others) < 1e-9, axis=1)
            cmap = plt.get_cmap(CMAPS[axis])
            for k in np.flatnonzero(single):
                log = _log(df.iloc[k])
                if log is None:
                    continue
                value = styles[k, c]
                color = "0.3" if abs(value) < 1e-9 else cmap(0.15 + 0.6 * (value + 1.0) / 2.0)
                ax.plot(log.robot_states[:, 0], log.robot_states[:, 1], color=color, lw=1.0, alpha=0.7)
            ax.set_title(f"{suite}[{index}] - {axis} (dark -1, light +1)", fontsize=9)
    fig.tight_layout()
    return _save(fig, Path(out or Path(root) / "report" / "figures" / "fig_sweep"))


def compose_figure(root, out=None) -> list[Path]:
    """One panel per scene; one colour per composed style, all seeds overlaid."""
    df = _episodes(root)
    labels = sorted(df["planner_label"].unique())
    colors = {lab: plt.get_cmap("tab10")(i % 10) for i, lab in enumerate(labels)}
    scenes = sorted({(s, int(i)) for s, i in zip(df["suite"], df["index"])})
    fig, axes = plt.subplots(1, len(scenes), figsize=(4.5 * len(scenes), 4.2), squeeze=False)
    for c, (suite, index) in enumerate(scenes):
        ax = axes[0, c]
        _draw_scene(ax, suite, index)
        rows = df[(df["suite"] == suite) & (df["index"] == index)]
        drawn = set()
        for _, row in rows.iterrows():
            log = _log(row)
            if log is None:
                continue
            lab = row["planner_label"]
            ax.plot(log.robot_states[:, 0], log.robot_states[:, 1], color=colors[lab], lw=1.0, alpha=0.7,
                    label=lab if lab not in drawn else None)
            drawn.add(lab)
        ax.set_title(f"{suite}[{index}]", fontsize=9)
    axes[0, -1].legend(fontsize=6, loc="upper right")
    fig.tight_layout()
    return _save(fig, Path(out or Path(root) / "report" / "figures" / "fig_compose"))


def _save(fig, stem: Path) -> list[Path]:
    paths = save_figure(fig, stem, dpi=130)
    plt.close(fig)
    return paths


def main(argv=None) -> None:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("kind", choices=["sweep", "compose"])
    p.add_argument("root")
    p.add_argument("--out", default=None)
    args = p.parse_args(argv)
    paths = (sweep_figure if args.kind == "sweep" else compose_figure)(args.root, args.out)
    for path in paths:
        print(path)


if __name__ == "__main__":
    main()
