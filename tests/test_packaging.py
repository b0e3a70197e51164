"""The configs are package data: a built wheel holds every ``conf/**/*.yaml`` (and the union sweeper plugin
and the shipped checkpoints), and ``python -m bench.evaluate`` runs from the wheel's content alone, from a
directory outside the checkout (the dependencies come from the current environment; no network)."""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
import zipfile
from pathlib import Path

import pandas as pd
import pytest

REPO = Path(__file__).resolve().parent.parent
#: what a source copy for the build leaves out (results, caches, build outputs of earlier builds)
SKIP = {".git", "results", "build", "dist", "data", "logs", ".venv", "__pycache__", ".pytest_cache", ".hypothesis"}


@pytest.fixture(scope="module")
def wheel(tmp_path_factory) -> Path:
    """The project's wheel, built from a copy of the working tree (so that no build output lands in it)."""
    tmp = tmp_path_factory.mktemp("wheel")
    src = tmp / "src"
    shutil.copytree(REPO, src, ignore=lambda d, names: [n for n in names if n in SKIP or n.endswith(".egg-info")])
    out = subprocess.run([sys.executable, "-m", "pip", "wheel", "--no-deps", "--no-build-isolation", "-q",
                          "-w", str(tmp / "dist"), str(src)], capture_output=True, text=True, timeout=300)
    assert out.returncode == 0, out.stderr[-3000:]
    (whl,) = (tmp / "dist").glob("*.whl")
    return whl


def test_wheel_holds_every_config_and_checkpoint(wheel):
    names = set(zipfile.ZipFile(wheel).namelist())
    def project(pattern):
        return {p.relative_to(REPO).as_posix() for p in REPO.glob(pattern)
                if not SKIP & set(p.relative_to(REPO).parts)}

    configs = project("conf/**/*.yaml")
    checkpoints = project("*/**/checkpoints/*.pt")
    assert len(configs) > 40 and checkpoints
    assert configs - names == set()
    assert checkpoints - names == set()
    assert {"conf/__init__.py", "hydra_plugins/sogudiff_bench_sweeper/union_sweeper.py"} <= names
    assert not any(n.startswith(("tests/", "results/")) for n in names)


def test_wheel_holds_the_recorded_crowds(wheel, tmp_path):
    """The ETH/UCY files of the eth_ucy suites and their provenance note are package data, read from the
    installed package."""
    names = set(zipfile.ZipFile(wheel).namelist())
    folder = "envs/scenarios/recordings/eth_ucy"
    files = {p.relative_to(REPO).as_posix() for p in (REPO / folder).iterdir()}
    assert len(files) == 7 and f"{folder}/README.md" in files and f"{folder}/biwi_eth.txt" in files
    assert files - names == set()
    site = tmp_path / "site"
    zipfile.ZipFile(wheel).extractall(site)
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    env.update(PYTHONPATH=str(site))
    out = subprocess.run([sys.executable, "-c", "from envs.scenarios import eth_ucy, get_scene\n"
                          "print(get_scene('eth_ucy_zara1', 0).num_pedestrians, eth_ucy.DATA_DIR)"],
                         cwd=tmp_path, env=env, capture_output=True, text=True, timeout=300)
    assert out.returncode == 0, out.stderr[-3000:]
    n, path = out.stdout.split()
    assert int(n) > 0 and path.startswith(str(site))


def test_evaluate_runs_from_the_wheel_in_another_directory(wheel, tmp_path):
    site = tmp_path / "site"
    zipfile.ZipFile(wheel).extractall(site)
    cwd = tmp_path / "elsewhere"
    cwd.mkdir()
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    env.update(PYTHONPATH=str(site), HYDRA_FULL_ERROR="1")

    def run(*args):
        return subprocess.run([sys.executable, *args], cwd=cwd, env=env, capture_output=True, text=True,
                              timeout=300)

    # the wheel's copy is the one imported; a checkpoint named by its path in the repository resolves too
    out = run("-c", "import bench, conf, planners\n"
                    "from planners.sogudiff.planner import resolve_checkpoint\n"
                    "print(bench.__file__, conf.__file__, planners.__file__)\n"
                    "print(resolve_checkpoint('planners/sogudiff/checkpoints/sogudiff_joint.pt'))")
    assert out.returncode == 0, out.stderr[-3000:]
    assert all(p.startswith(str(site)) for p in out.stdout.split()), out.stdout
    # the union sweeper plugin is found (the pareto_prox preset names it)
    out = run("-m", "bench.evaluate", "experiment=pareto_prox", "--cfg", "hydra")
    assert out.returncode == 0, out.stderr[-3000:]
    assert "union_sweeper.UnionSweeper" in out.stdout
    out = run("-m", "bench.evaluate", "planner=straight", "suite.stop=2", "run.progress=false")
    assert out.returncode == 0, out.stderr[-3000:]
    (parquet,) = (cwd / "results" / "default" / "single").glob("*/episodes.parquet")
    assert len(pd.read_parquet(parquet)) == 2
