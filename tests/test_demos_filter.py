"""Progress-matched curation of demonstrations (planners/sogudiff/data/filters.py)."""

import json

import numpy as np
import pytest

from planners.sogudiff.data.dataset import FIELDS, DemoDataset
from planners.sogudiff.data.filters import filter_dir, keep_mask, main, progress


def _shard(progress_x, scene_ids, arms):
    """A shard whose plans end at (x, 0.3) with the goal straight ahead (progress = x)."""
    k = len(progress_x)
    data = {key: np.zeros((k, *tail), dtype=dtype) for key, (tail, dtype) in FIELDS.items()}
    data["traj_xy"][:, :, 0] = np.linspace(0, 1, 32)[None] * np.asarray(progress_x)[:, None]
    data["traj_xy"][:, -1, 1] = 0.3
    data["goal"][:] = (5.0, 0.0)
    data["scene_id"][:] = scene_ids
    data["arm"][:] = arms
    data["style"][:, 1] = np.where(np.asarray(arms) == 1, 1.0, 0.0)
    data["maps"] = np.zeros((1, 50, 50), np.uint8)
    return data


def test_progress_is_the_final_waypoint_along_the_goal():
    traj = np.zeros((2, 32, 2))
    traj[0, -1] = (1.0, 1.0)
    traj[1, -1] = (0.0, 2.0)
    goal = np.array([[3.0, 0.0], [0.0, -4.0]])
    np.testing.assert_allclose(progress(traj, goal), [1.0, -2.0])


def test_keep_mask_drops_styled_plans_slower_than_neutral():
    #            scene 1: neutral 1.0 / 1.2 (mean 1.1), styled 1.05, 0.95, 0.91;  scene 2: styled only
    data = _shard([1.0, 1.2, 1.05, 0.95, 0.91, 0.2], [1, 1, 1, 1, 1, 2], [0, 0, 1, 1, 1, 1])
    assert keep_mask(data, 0.1).tolist() == [True, True, True, False, False, True]
    assert keep_mask(data, 0.2).tolist() == [True, True, True, True, True, True]
    assert keep_mask(data, 0.0).tolist() == [True, True, False, False, False, True]
    with pytest.raises(ValueError, match="max_loss"):
        keep_mask(data, -0.1)


def test_filter_dir_writes_a_loadable_set_and_refuses_other_parameters(tmp_path, capsys):
    src, dst = tmp_path / "src", tmp_path / "dst"
    src.mkdir()
    np.savez_compressed(src / "shard_00000.npz", **_shard([1.0, 0.5, 0.98], [7, 7, 7], [0, 1, 1]))
    (src / "shard_00000.json").write_text(json.dumps({"shard": 0, "samples": 3}))
    (src / "generator.json").write_text(json.dumps({"source": "test"}))
    result = filter_dir(src, dst, 0.1)
    assert (result["samples_in"], result["samples"]) == (3, 2)
    data = DemoDataset(dst)
    assert len(data) == 2 and json.loads((dst / "shard_00000.json").read_text())["samples"] == 2
    assert sorted(p.name for p in dst.iterdir()) == ["filter.json", "generator.json", "shard_00000.json",
                                                     "shard_00000.npz"]  # no temporary file left
    assert filter_dir(src, dst, 0.1) == json.loads((dst / "filter.json").read_text())  # rerun: no-op
    assert main([str(src), str(dst), "--max-loss", "0.3"]) == 2
    assert "other parameters" in capsys.readouterr().err
    with pytest.raises(ValueError, match="no shard"):
        filter_dir(tmp_path / "empty", tmp_path / "out", 0.1)


def test_axes_limits_the_filter_to_the_named_axes(tmp_path):
    # scene 1: neutral 1.0; a slow pass-styled plan (0.5) and a slow prox-styled plan (0.4)
    data = _shard([1.0, 0.5, 0.4], [1, 1, 1], [0, 1, 1])
    data["style"][2] = (1.0, 0.0, 0.0, 0.0)
    assert keep_mask(data, 0.1).tolist() == [True, False, False]
    assert keep_mask(data, 0.1, axes=["prox"]).tolist() == [True, True, False]
    assert keep_mask(data, 0.1, axes=["pass", "yield"]).tolist() == [True, False, True]
    with pytest.raises(ValueError, match="allowed: a non-empty subset"):
        keep_mask(data, 0.1, axes=["speed"])
    src, dst = tmp_path / "src", tmp_path / "dst"
    src.mkdir()
    np.savez_compressed(src / "shard_00000.npz", **data)
    assert filter_dir(src, dst, 0.1, axes=["prox"])["samples"] == 2
    assert json.loads((dst / "filter.json").read_text())["axes"] == ["prox"]
    with pytest.raises(ValueError, match="other parameters"):
        filter_dir(src, dst, 0.1)  # the same max_loss over every axis is another data set
