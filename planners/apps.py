"""The one Hydra entry of the training and data apps (``python -m planners.sogudiff.train``,
``python -m planners.sogudiff.data.demos``, ``python -m baselines.value_rl.train``).

Each app defines its task function ``task(cfg)`` in its own module and calls :func:`run_app` from its
``main()``: the configs are ``conf/<config_name>.yaml`` of the repository, found relative to the
app's file as Hydra resolves a ``config_path``, and the job is named after the app's module as
before.  :func:`print_summary` is the one-line result an app prints to stderr.
"""

from __future__ import annotations

import inspect
import os
import sys
from pathlib import Path
from typing import Callable

CONF_DIR = Path(__file__).resolve().parents[1] / "conf"
VERSION_BASE = "1.3"


def run_app(task: Callable, config_name: str) -> None:
    """Run ``task`` as the Hydra app of ``conf/<config_name>.yaml`` (command-line overrides from ``sys.argv``)."""
    import hydra

    here = Path(inspect.getfile(task)).resolve().parent
    config_path = os.path.relpath(CONF_DIR, here)
    hydra.main(version_base=VERSION_BASE, config_path=config_path, config_name=config_name)(task)()


def print_summary(tag: str, label: str, values: dict) -> None:
    """``[tag] label: k=v, ...`` on stderr (floats with 4 significant digits)."""
    print(f"[{tag}] {label}: " + ", ".join(f"{k}={v:.4g}" if isinstance(v, float) else f"{k}={v}"
                                          for k, v in values.items()), file=sys.stderr)
