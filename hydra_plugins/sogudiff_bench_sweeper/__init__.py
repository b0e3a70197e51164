"""Hydra plugins of the benchmark (Hydra loads plugins only from the ``hydra_plugins`` namespace package)."""
