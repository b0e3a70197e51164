"""User scene files (suite ``yaml:<path>``): checked whole before a job runs, positions on the map, the
``suite=yaml:<path>`` command form, job directories named by the file's stem, the documented example."""

from __future__ import annotations

import os
import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from omegaconf import OmegaConf

from bench.evaluate import job_dirname, _yaml_suite_argv, evaluate, suite_range
from envs.scenarios import dump_yaml_suite, get_scene, load_yaml_suite, yaml_suite

REPO = Path(__file__).resolve().parent.parent
EXAMPLE = REPO / "docs" / "examples" / "scenes.yaml"

GOOD = "  - robot: {start: [0, 0, 0], goal: [4, 0]}\n"
#: A 6 m x 4 m room, x in [-1, 5), y in [-2, 2), with a wall block at x in [2, 4), y in [1, 2).
ROOM = """    map:
      resolution: 1.0
      origin: [-1, -2]
      rows: ["...##.", "......", "......", "......"]
"""


def _write(tmp_path, body: str, name="scenes.yaml") -> Path:
    path = tmp_path / name
    path.write_text("scenes:\n" + body)
    return path


def _job_cfg(suite: str, stop=None):
    return OmegaConf.create({
        "planner": {"_target_": "planners.simple.StraightToGoal"},
        "suite": {"name": suite, "start": 0, "stop": stop},
        "env": {"dt": 0.25, "time_limit": 25.0, "robot_visible": False, "num_observed": 10},
        "run": {"batch_size": 4, "seed": 0, "save_logs": False, "progress": False, "flush_seconds": 0.0},
    })


def test_every_broken_scene_is_listed_before_any_episode_runs(tmp_path):
    path = _write(tmp_path, GOOD
                  + "  - robot: {start: [0, 0, 0]}\n"
                  + GOOD
                  + "  - robot: {start: [0, 0, 0], goal: [9, 0]}\n" + ROOM
                  + "  - robot: {start: [0, 0, 0], goal: [4, 0]}\n    pedestrians: [{velocity: [1, 0]}]\n")
    with pytest.raises(ValueError) as info:
        load_yaml_suite(path)
    lines = str(info.value).splitlines()
    assert "3 of 5 scenes are invalid" in lines[0]
    assert [line.split(":")[0].strip() for line in lines[1:]] == [
        "scenes[1].robot", "scenes[3].robot.goal", "scenes[4].pedestrians[0]"]
    assert "missing required key 'goal'" in lines[1] and "outside the map" in lines[2] and "'position'" in lines[3]
    with pytest.raises(ValueError, match=r"(?s)scenes\[1\].*scenes\[3\].*scenes\[4\]"):
        suite_range(_job_cfg(f"yaml:{path}").suite)
    out = tmp_path / "job"
    with pytest.raises(ValueError, match="3 of 5 scenes"):
        evaluate(_job_cfg(f"yaml:{path}"), out)
    assert not (out / "episodes.parquet").exists()  # not even the good scenes 0 and 2 ran


@pytest.mark.parametrize("body,key", [
    ("  - robot: {start: [-3, 0, 0], goal: [4, 0]}\n", "scenes[0].robot.start"),
    ("  - robot: {start: [0, 0, 0], goal: [4, 2.5]}\n", "scenes[0].robot.goal"),
    ("  - robot: {start: [0, 0, 0], goal: [4, 0]}\n    pedestrians: [{position: [6, 1]}]\n",
     "scenes[0].pedestrians[0].position"),
    ("  - robot: {start: [0, 0, 0], goal: [4, 0]}\n    pedestrians: [{position: [3, -1], goal: [3, -7]}]\n",
     "scenes[0].pedestrians[0].goal"),
    # the default goal (position + velocity * 30 s) leaves the room as well
    ("  - robot: {start: [0, 0, 0], goal: [4, 0]}\n    pedestrians: [{position: [3, -1], velocity: [0.5, 0]}]\n",
     "scenes[0].pedestrians[0].goal: the default goal"),
], ids=["robot.start", "robot.goal", "ped.position", "ped.goal", "ped.default_goal"])
def test_positions_outside_the_map_are_rejected(tmp_path, body, key):
    extent = r"outside the map \(x in \[-1, 5\), y in \[-2, 2\)\)"
    with pytest.raises(ValueError, match=rf"{re.escape(key)}.*{extent}"):
        load_yaml_suite(_write(tmp_path, body + ROOM))


@pytest.mark.parametrize("body,key", [
    ("  - robot: {start: [2.5, 1.5, 0], goal: [4, 0]}\n", "scenes[0].robot.start"),
    ("  - robot: {start: [0, 0, 0], goal: [2.2, 1.2]}\n", "scenes[0].robot.goal"),
    ("  - robot: {start: [0, 0, 0], goal: [4, 0]}\n    pedestrians: [{position: [2.5, 1.5]}]\n",
     "scenes[0].pedestrians[0].position"),
    ("  - robot: {start: [0, 0, 0], goal: [4, 0]}\n    pedestrians: [{position: [3, -1], goal: [2.5, 1.5]}]\n",
     "scenes[0].pedestrians[0].goal"),
], ids=["robot.start", "robot.goal", "ped.position", "ped.goal"])
def test_positions_in_walls_are_rejected(tmp_path, body, key):
    with pytest.raises(ValueError, match=rf"{re.escape(key)}: \[.*\] lies inside a wall"):
        load_yaml_suite(_write(tmp_path, body + ROOM))


def test_allow_outside_accepts_off_grid_points_but_not_walls(tmp_path):
    body = "  - robot: {start: [0, 0, 0], goal: [9, 0]}\n    pedestrians: [{position: [3, -1], velocity: [0.5, 0]}]\n"
    (scene,) = load_yaml_suite(_write(tmp_path, body + ROOM + "      allow_outside: true\n"))
    np.testing.assert_allclose(scene.ped_goals[0], [3 + 0.5 * 30, -1])
    with pytest.raises(ValueError, match=r"pedestrians\[0\].position.*inside a wall"):
        load_yaml_suite(_write(tmp_path, "  - robot: {start: [0, 0, 0], goal: [9, 0]}\n"
                               "    pedestrians: [{position: [2.5, 1.5]}]\n" + ROOM + "      allow_outside: true\n"))
    with pytest.raises(ValueError, match=r"map.allow_outside: expected true or false"):
        load_yaml_suite(_write(tmp_path, GOOD + ROOM + "      allow_outside: 1\n"))


def test_dump_marks_scenes_with_points_off_the_grid(tmp_path):
    """Built-in map scenes put pedestrian goals beyond their grid; the dump says so and loads back unchanged."""
    scene = next(s for s in (get_scene("training", i) for i in range(20)) if s.occupancy is not None)
    path = dump_yaml_suite([scene], tmp_path / "dumped.yaml")
    assert "allow_outside: true" in path.read_text()
    (back,) = load_yaml_suite(path)
    assert back.replace(suite=scene.suite, index=scene.index).same_as(scene)


def test_invalid_yaml_names_the_file(tmp_path):
    path = tmp_path / "broken.yaml"
    path.write_text("scenes:\n  - robot: {start: [0, 0, 0], goal: [4, 0]\n")
    with pytest.raises(ValueError, match=r"broken.yaml.*not a valid YAML file"):
        load_yaml_suite(path)


def test_suite_overrides_are_rewritten_to_suite_name():
    assert _yaml_suite_argv(["-m", "planner=orca", "suite=yaml:a/b.yaml", "suite.stop=2"]) == [
        "-m", "planner=orca", "suite.name=yaml:a/b.yaml", "suite.stop=2"]
    assert _yaml_suite_argv(["suite=yaml:a.yaml,yaml:b.yaml"]) == ["suite.name=yaml:a.yaml,yaml:b.yaml"]
    unchanged = ["suite=geometric", "+suite=yaml:a.yaml", "~suite=yaml:a.yaml", "suite.name=yaml:a.yaml",
                 "hydra.run.dir=x/suite=yaml:a"]
    assert _yaml_suite_argv(unchanged) == unchanged
    with pytest.raises(ValueError, match="cannot mix"):
        _yaml_suite_argv(["suite=geometric,yaml:a.yaml"])


def test_job_dirname_uses_the_file_stem():
    assert job_dirname("planner=orca,suite.name=yaml:path/to/my_scenes.yaml") == (
        "planner=orca,suite.name=yaml:my_scenes")
    assert job_dirname("planner=orca,suite.name=yaml\\:/abs/two.yaml,suite.stop=2") == (
        "planner=orca,suite.name=yaml:two,suite.stop=2")
    kept = "planner.checkpoint=a/b.pt,planner.style={prox:0,pass:-1},planner=sogudiff,suite=geometric_100"
    assert job_dirname(kept) == kept and job_dirname("") == ""


def _evaluate_cli(*args, cwd) -> subprocess.CompletedProcess:
    env = {**os.environ, "HYDRA_FULL_ERROR": "1"}
    return subprocess.run([sys.executable, "-m", "bench.evaluate", *args, "run.progress=false"], cwd=cwd,
                          capture_output=True, text=True, timeout=180, env=env)


def test_suite_equals_yaml_command_runs(tmp_path):
    path = _write(tmp_path, GOOD + "  - robot: {start: [0, 0, 0], goal: [0, 4]}\n", name="two.yaml")
    out = _evaluate_cli("planner=straight", f"suite=yaml:{path}", f"hydra.run.dir={tmp_path / 'job'}", cwd=REPO)
    assert out.returncode == 0, out.stderr[-3000:]
    df = pd.read_parquet(tmp_path / "job" / "episodes.parquet")
    assert sorted(df["index"]) == [0, 1] and set(df["suite"]) == {f"yaml:{path}"}


def test_sweep_of_yaml_files_names_job_directories_by_stem(tmp_path):
    (tmp_path / "deep" / "er").mkdir(parents=True)
    for name in ("a.yaml", "b.yaml"):
        _write(tmp_path / "deep" / "er", GOOD, name=name)
    out = _evaluate_cli("-m", "planner=straight", "suite=yaml:deep/er/a.yaml,yaml:deep/er/b.yaml", "run.report=false",
                        cwd=tmp_path)
    assert out.returncode == 0, out.stderr[-3000:]
    jobs = sorted(p.parent.relative_to(tmp_path).as_posix() for p in tmp_path.rglob("episodes.parquet"))
    assert jobs == ["results/default/planner=straight,suite.name=yaml:a",
                    "results/default/planner=straight,suite.name=yaml:b"]


def test_broken_file_fails_the_command_with_the_list(tmp_path):
    path = _write(tmp_path, GOOD + "  - robot: {start: [0, 0], goal: [4, 0]}\n  - robot: {goal: [1, 0]}\n")
    out = _evaluate_cli("planner=straight", f"suite=yaml:{path}", f"hydra.run.dir={tmp_path / 'job'}", cwd=REPO)
    assert out.returncode != 0
    assert "scenes[1].robot.start" in out.stderr and "scenes[2].robot: missing required key 'start'" in out.stderr
    assert not (tmp_path / "job" / "episodes.parquet").exists()


def test_documented_example_loads_and_runs(tmp_path):
    scenes = load_yaml_suite(EXAMPLE)
    assert [s.meta["name"] for s in scenes] == ["head_on", "crossing", "group", "corridor_pillar"]
    assert scenes[3].occupancy is not None and list(scenes[2].ped_group_ids) == [0, 0]
    cfg = _job_cfg(f"yaml:{EXAMPLE}", stop=1)
    cfg.planner = OmegaConf.load(REPO / "conf" / "planner" / "orca.yaml")
    df = evaluate(cfg, tmp_path)
    assert len(df) == 1 and df["outcome"].iloc[0] == "success"


def test_scenes_doc_documents_every_key():
    """docs/scenes.md describes every key the loader accepts (a key added to the loader must be documented)."""
    doc = (REPO / "docs" / "scenes.md").read_text()
    keys = yaml_suite._SCENE_KEYS | yaml_suite._ROBOT_KEYS | yaml_suite._PED_KEYS | yaml_suite._MAP_KEYS
    missing = sorted(k for k in keys | {"defaults", "scenes"} if f"`{k}`" not in doc)
    assert not missing, f"keys of the YAML format missing from docs/scenes.md: {missing}"
