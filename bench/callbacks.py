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
        print(f"[report] {root}:")
        for kind, path in paths.items():
            print(f"  {kind}: {path}")
