import json

import numpy as np
import pytest
from omegaconf import OmegaConf

from planners.sogudiff.data.demos import draw_styles, generate_shard, generator_config
from planners.sogudiff.conditioning import ARMS
from planners.sogudiff.data.card import build_manifest, card


def demo_cfg(out_dir, **kw):
    base = dict(out_dir=str(out_dir), arm="single_axis", shard=0, scenes_per_shard=2, first_scene=0,
                styles_per_scene=3, corner_prob=0.2, budget="default", seed=0, progress=False)
    base.update(kw)
    return OmegaConf.create(base)


def test_style_draws_follow_the_arms():
    rng = np.random.default_rng(0)
    single = draw_styles(rng, "single_axis", 200)
    assert single[0][1] == ARMS["neutral"] and not single[0][0].any()
    assert all(np.count_nonzero(s) == 1 and a == ARMS["axis"] for s, a in single[1:])
    joint = draw_styles(rng, "joint", 400)
    corners = [s for s, a in joint if a == ARMS["corner"]]
    assert corners and all(np.all(np.abs(c) == 1) for c in corners)
    assert all(np.all(np.abs(s) <= 1) for s, _ in joint)
    with pytest.raises(ValueError, match="arm"):
        draw_styles(rng, "both", 3)


def test_shard_is_deterministic_resumable_and_pinned(tmp_path):
    p1 = generate_shard(demo_cfg(tmp_path / "a"))
    p2 = generate_shard(demo_cfg(tmp_path / "b"))
    with np.load(p1) as a, np.load(p2) as b:
        assert set(a.files) == set(b.files)
        for k in a.files:
            assert np.array_equal(a[k], b[k]), k
        K = a["traj_xy"].shape[0]
        assert a["traj_xy"].shape == (K, 32, 2) and a["obstacles"].shape == (K, 10, 4)
        assert a["maps"].shape[1:] == (50, 50) and a["scene_map_index"].max() < a["maps"].shape[0]
        assert np.allclose(a["traj_xy"][:, 0], 0.0, atol=1e-6)
        singles = a["style"][a["arm"] == ARMS["axis"]]
        assert np.all(np.count_nonzero(singles, axis=1) == 1)
    mtime = p1.stat().st_mtime_ns
    assert generate_shard(demo_cfg(tmp_path / "a")) == p1 and p1.stat().st_mtime_ns == mtime  # skipped
    with pytest.raises(ValueError, match="different generator config"):
        generate_shard(demo_cfg(tmp_path / "a", styles_per_scene=4, shard=1))
    with pytest.raises(ValueError, match="budget"):
        generate_shard(demo_cfg(tmp_path / "c", budget="huge"))
    manifest = build_manifest(tmp_path / "a")
    assert manifest["samples"] == K and manifest["shards"] == ["shard_00000.npz"]
    assert json.loads((tmp_path / "a" / "manifest.json").read_text())["counts"] == manifest["counts"]
    assert "single-axis labels" in card(manifest)


def test_axes_restrict_the_single_axis_draws():
    rng = np.random.default_rng(1)
    draws = draw_styles(rng, "single_axis", 300, axes=["pass"])
    styled = np.array([s for s, _ in draws[1:]])
    assert np.all(styled[:, [0, 2, 3]] == 0) and np.all(styled[:, 1] != 0)
    assert styled[:, 1].min() < -0.9 and styled[:, 1].max() > 0.9  # U(-1, 1)
    two = np.array([s for s, _ in draw_styles(rng, "single_axis", 300, axes=["prox", "group"])[1:]])
    assert np.all(two[:, [1, 2]] == 0) and (two[:, 0] != 0).any() and (two[:, 3] != 0).any()
    for bad in (["pass", "pass"], [], ["speed"]):
        with pytest.raises(ValueError, match="axes"):
            draw_styles(rng, "single_axis", 3, axes=bad)


def test_encounter_source_and_axes_are_pinned_only_when_not_default(tmp_path):
    assert "source" not in generator_config(demo_cfg(tmp_path))
    assert "axes" not in generator_config(demo_cfg(tmp_path, axes=["prox", "pass", "yield", "group"]))
    cfg = demo_cfg(tmp_path / "enc", source="training_encounters", axes=["pass"], scenes_per_shard=2)
    gen = generator_config(cfg)
    assert gen["source"] == "training_encounters" and gen["axes"] == ["pass"]
    path = generate_shard(cfg)
    with np.load(path) as z:
        styled = z["style"][z["arm"] == ARMS["axis"]]
        assert len(styled) and np.all(styled[:, [0, 2, 3]] == 0) and np.all(styled[:, 1] != 0)
    with pytest.raises(ValueError, match="different generator config"):
        generate_shard(demo_cfg(tmp_path / "enc", shard=1, scenes_per_shard=2))
    with pytest.raises(ValueError, match="source"):
        generate_shard(demo_cfg(tmp_path / "x", source="geometric"))


def test_generator_file_written_by_racing_jobs(tmp_path, monkeypatch):
    """Two shard jobs that both find no generator.json (a joblib sweep starting) both succeed; a job of
    another config that loses the race is refused."""
    import json
    import os

    from planners.sogudiff.data.demos import check_generator

    gen = {"arm": "single_axis", "seed": 0}
    real_exists = type(tmp_path).exists
    monkeypatch.setattr(type(tmp_path), "exists", lambda self: False if self.name == "generator.json"
                        else real_exists(self))  # every job sees no file yet
    check_generator(tmp_path, gen)
    monkeypatch.setattr(os, "getpid", lambda: 424242)  # the second job has its own temporary file
    check_generator(tmp_path, gen)
    assert json.loads((tmp_path / "generator.json").read_text()) == gen
    assert sorted(p.name for p in tmp_path.iterdir()) == ["generator.json"]
    monkeypatch.undo()
    with pytest.raises(ValueError, match="different generator config"):
        check_generator(tmp_path, {**gen, "seed": 1})
