"""Hydra callbacks: aggregate a whole sweep directory when a multirun ends."""

from __future__ import annotations

from pathlib import Path

from hydra.experimental.callback import Callback
from omegaconf import DictConfig


class ReportOnMultirunEnd(Callback):
    """After ``-m``, write the tables and figures of :mod:`bench.report` for the sweep directory."""

    def on_multirun_end(self, config: DictConfig, **kwargs) -> None:
        if not bool(config.get("run", {}).get("report", True)):
            return
        from bench.report import write_report

        root = Path(config.hydra.sweep.dir)
        try:
            paths = write_report(root)
        except Exception as exc:  # a report failure must not hide the finished jobs
            print(f"[report] could not aggregate {root}: {exc}")
            return
        figure = config.get("figure")
        if figure in ("sweep", "compose"):
            from bench.figures import compose_figure, sweep_figure

            try:
                for i, p in enumerate((sweep_figure if figure == "sweep" else compose_figure)(root)):
                    paths[f"fig_{figure}_{i}"] = p
            except Exception as exc:
                print(f"[report] could not draw the {figure} figure for {root}: {exc}")
        print(f"[report] {root}:")
        for kind, path in paths.items():
            print(f"  {kind}: {path}")
