"""The code style the project keeps (``[tool.ruff]`` in pyproject.toml: pycodestyle errors and warnings,
pyflakes, lines of at most 120 characters); ruff comes with the ``dev`` extra."""

import subprocess
import sys
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parent.parent


def test_ruff_finds_nothing():
    pytest.importorskip("ruff", reason="ruff is in the dev extra: pip install -c constraints.txt -e '.[dev]'")
    out = subprocess.run([sys.executable, "-m", "ruff", "check", "--no-cache", "."], cwd=REPO, capture_output=True,
                         text=True, timeout=120)
    assert out.returncode == 0, out.stdout[-4000:] + out.stderr[-2000:]
