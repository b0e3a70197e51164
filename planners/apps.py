"""The one Hydra entry of the training and data apps (``python -m planners.sogudiff.train``,
``python -m planners.sogudiff.data.demos``, ``python -m baselines.value_rl.train``).

Each app defines its task function ``task(cfg)`` in its own module and calls :func:`run_app` from its
``main()``: the configs are ``conf/<config_name>.yaml``, read from the installed ``conf`` package
(``pkg://conf``, so an installed wheel works from any directory), and the job is named after the app's
module.  :func:`print_summary` is the one-line result an app prints to stderr.
"""

from __future__ import annotations

import sys
from typing import Callable

CONFIG_PATH = "pkg://conf"
VERSION_BASE = "1.3"


def run_app(task: Callable, config_name: str) -> None:
    """Run ``task`` as the Hydra app of ``conf/<config_name>.yaml`` (command-line overrides from ``sys.argv``)."""
    import hydra

    hydra.main(version_base=VERSION_BASE, config_path=CONFIG_PATH, config_name=config_name)(task)()


def print_summary(tag: str, label: str, values: dict) -> None:
    """``[tag] label: k=v, ...`` on stderr (floats with 4 significant digits)."""
    print(f"[{tag}] {label}: " + ", ".join(f"{k}={v:.4g}" if isinstance(v, float) else f"{k}={v}"
                                          for k, v in values.items()), file=sys.stderr)
