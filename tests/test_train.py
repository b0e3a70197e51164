"""SoGuDiff training: data loader, structured dropout, schedule, resumable checkpoints, and that a tiny
run learns (planners/sogudiff/train.py, dataset.py)."""

from __future__ import annotations

import csv
import json
from pathlib import Path

import numpy as np
import pytest
import torch
from hydra import compose, initialize_config_dir

from planners.sogudiff.data.dataset import SCENE_ID_STRIDE, DemoDataset, EpochSampler
from planners.sogudiff.model.checkpoint import load_checkpoint
from planners.sogudiff.runtime.sampler import GuidedSampler
from planners.sogudiff.train import MASK_NAMES, Trainer, draw_masks, lr_factor, mask_probabilities, train

CONF = Path(__file__).resolve().parents[1] / "conf"
TINY_MODEL = ["sogudiff_model.token_dim=32", "sogudiff_model.encoder_ff=64", "sogudiff_model.map_channels=[8,16]",
              "sogudiff_model.channels=[16,32]", "sogudiff_model.attention_levels=[1]",
              "sogudiff_model.up_attention_levels=[0,1]", "sogudiff_model.time_embed_dim=32",
              "sogudiff_model.time_freq_dim=16"]


# ---------------------------------------------------------------------------------------------- synthetic data
def synthetic_demo(rng, style, has_ped):
    """A straight line to the goal, bent sideways when a pedestrian stands ahead: the lateral offset at
    the end is ``-0.6 * s_pass`` (pass +1 = right-hand side = -y) and its size grows with ``s_prox``;
    ``s_yield`` slows the robot down (25 % at +1).  Returns traj [32, 2], start, goal, obstacles, mask."""
    goal = np.array([rng.uniform(3.0, 6.0), rng.uniform(-0.5, 0.5)])
    v0 = rng.uniform(0.7, 1.0)
    v = v0 * (1.0 - 0.25 * style[2])
    t = np.arange(32) * 0.05
    d = goal / np.linalg.norm(goal)
    n = np.array([-d[1], d[0]])
    if has_ped:
        lateral = -0.6 * style[1] if style[1] != 0 else 0.35 * (1.0 + 0.8 * style[0])
    else:
        lateral = 0.0
    lateral += rng.normal(0, 0.02)
    ramp = (t / t[-1]) ** 2
    traj = (v * t)[:, None] * d + (lateral * ramp)[:, None] * n
    obstacles = np.zeros((10, 4))
    mask = np.zeros(10, bool)
    if has_ped:
        obstacles[0] = [rng.uniform(1.8, 2.5), rng.normal(0, 0.05), -rng.uniform(0.3, 0.8), 0.0]
        mask[0] = True
    for j in range(1, 1 + rng.integers(0, 3)):
        obstacles[j] = [rng.uniform(-3, 4), rng.choice([-1, 1]) * rng.uniform(2.5, 4.0), rng.normal(0, 0.5),
                        rng.normal(0, 0.5)]
        mask[j] = True
    start = np.array([v0, 0.0])  # the start state does not reveal the style
    return traj, start, goal, obstacles, mask


def write_synthetic_dataset(out_dir: Path, scenes=240, styles=5, shards=2, seed=0) -> Path:
    """Single-axis-labelled demonstrations in the data-set format (manifest + shards)."""
    rng = np.random.default_rng(seed)
    out_dir.mkdir(parents=True, exist_ok=True)
    names, per_shard = [], int(np.ceil(scenes / shards))
    counts = {"neutral": 0, "axis": 0}
    for s in range(shards):
        f = {k: [] for k in ("traj_xy", "start", "goal", "obstacles", "obstacle_mask", "scene_map_index", "has_map",
                             "style", "arm", "cost", "stopping", "scene_id", "mode")}
        maps = []
        for sid in range(s * per_shard, min((s + 1) * per_shard, scenes)):
            has_ped = rng.random() < 0.75
            has_map = rng.random() < 0.5
            occ = np.zeros((50, 50), np.uint8)
            if has_map:
                occ[rng.integers(0, 5), :] = 1  # a far wall
            maps.append(occ)
            for j in range(styles):
                style = np.zeros(4)
                if j > 0:
                    style[rng.integers(0, 4)] = rng.uniform(-1, 1)
                scene_rng = np.random.default_rng([seed, sid])  # the same scene under every style
                traj, start, goal, obst, mask = synthetic_demo(scene_rng, style, has_ped)
                f["traj_xy"].append(traj)
                f["start"].append(start)
                f["goal"].append(goal)
                f["obstacles"].append(obst)
                f["obstacle_mask"].append(mask)
                f["scene_map_index"].append(len(maps) - 1)
                f["has_map"].append(has_map)
                f["style"].append(style)
                f["arm"].append(0 if j == 0 else 1)
                f["cost"].append(0.5)
                f["stopping"].append(False)
                f["scene_id"].append(sid)
                f["mode"].append(0)
                counts["neutral" if j == 0 else "axis"] += 1
        name = f"shard_{s:05d}.npz"
        dtypes = {"obstacle_mask": bool, "has_map": bool, "stopping": bool, "scene_map_index": np.int32,
                  "arm": np.int8, "mode": np.int8, "scene_id": np.int64}
        np.savez_compressed(out_dir / name, maps=np.asarray(maps, np.uint8),
                            **{k: np.asarray(v, dtype=dtypes.get(k, np.float32)) for k, v in f.items()})
        names.append(name)
    manifest = {"shards": names, "counts": counts, "generator": {"synthetic": 1}}
    (out_dir / "manifest.json").write_text(json.dumps(manifest))
    return out_dir


@pytest.fixture(scope="module")
def data_dir(tmp_path_factory):
    return write_synthetic_dataset(tmp_path_factory.mktemp("demos"))


def make_cfg(data_dir, out_dir, *overrides):
    with initialize_config_dir(config_dir=str(CONF), version_base="1.3"):
        return compose("train", overrides=[f"data_dir={data_dir}", f"out_dir={out_dir}", "progress=false",
                                           "device=cpu", "threads=1", *overrides])


# ---------------------------------------------------------------------------------------------- data set
def test_dataset_loads_filters_and_splits_by_scene(data_dir):
    ds = DemoDataset(data_dir, arms=["neutral", "axis"])
    assert len(ds) == 240 * 5 and ds.maps.shape == (240, 50, 50)
    assert len(DemoDataset(data_dir, arms=["neutral"])) == 240
    train_idx, val_idx = ds.split(0.2, 10_000, seed=42)
    assert len(train_idx) + len(val_idx) == len(ds)
    assert abs(len(val_idx) - 0.2 * len(ds)) <= 5
    assert not set(ds.arrays["scene_id"][train_idx]) & set(ds.arrays["scene_id"][val_idx])
    np.testing.assert_array_equal(ds.split(0.2, 10_000, seed=42)[1], val_idx)
    stats = ds.norm_stats(train_idx)
    batch = ds.batch(train_idx[:16], stats)
    assert batch["x0"].shape == (16, 2, 32) and batch["cond"]["map"].shape == (16, 50, 50)
    obs = batch["cond"]["obstacles"]
    assert torch.all(obs[~batch["cond"]["obstacle_mask"]] == 0)  # padded rows stay zero
    # z-scores over real rows: mean ~0, std ~1
    all_b = ds.batch(train_idx, stats)
    real = all_b["cond"]["obstacles"][all_b["cond"]["obstacle_mask"]]
    assert real.mean(0).abs().max() < 1e-3 and (real.std(0) - 1).abs().max() < 0.01
    x = all_b["x0"].permute(0, 2, 1).reshape(-1, 2)
    assert x.mean(0).abs().max() < 1e-3 and (x.std(0) - 1).abs().max() < 0.01
    np.testing.assert_allclose(stats.denormalize_traj(all_b["x0"][:3].numpy()), ds.arrays["traj_xy"][train_idx[:3]],
                               atol=1e-5)


def test_dataset_of_several_folders_keeps_their_scenes_apart(data_dir, tmp_path):
    other = write_synthetic_dataset(tmp_path / "other", scenes=40, shards=2, seed=5)
    one, two = DemoDataset(data_dir), DemoDataset(other)
    both = DemoDataset([str(data_dir), other])
    assert len(both) == len(one) + len(two) and both.maps.shape[0] == one.maps.shape[0] + two.maps.shape[0]
    # both folders number their scenes from 0; the second folder's ids are offset, so no scene is shared
    assert set(one.arrays["scene_id"]) & set(two.arrays["scene_id"])
    ids = both.arrays["scene_id"]
    assert len(np.unique(ids)) == len(np.unique(one.arrays["scene_id"])) + len(np.unique(two.arrays["scene_id"]))
    tail = slice(len(one), None)
    np.testing.assert_array_equal(ids[tail], two.arrays["scene_id"] + SCENE_ID_STRIDE)
    np.testing.assert_array_equal(both.arrays["traj_xy"][tail], two.arrays["traj_xy"])
    np.testing.assert_array_equal(both.maps[both.arrays["scene_map_index"][tail]],
                                  two.maps[two.arrays["scene_map_index"]])
    train_idx, val_idx = both.split(0.2, 10_000, seed=42)
    assert not set(ids[train_idx]) & set(ids[val_idx])
    with pytest.raises(ValueError, match="twice"):
        DemoDataset([data_dir, data_dir])
    with pytest.raises(ValueError, match="empty list"):
        DemoDataset([])
    with pytest.raises(ValueError, match="not a directory"):
        DemoDataset([data_dir, tmp_path / "nope"])
    cfg = make_cfg(f"[{data_dir},{other}]", tmp_path / "run", "steps=2", "batch_size=8", "val_every=2",
                   "save_every=2", "log_every=1", "val_batches=1")
    assert list(cfg.data_dir) == [str(data_dir), str(other)]


def test_dataset_errors(tmp_path, data_dir):
    with pytest.raises(ValueError, match="not a directory"):
        DemoDataset(tmp_path / "nope")
    (tmp_path / "empty").mkdir()
    with pytest.raises(ValueError, match="no shards"):
        DemoDataset(tmp_path / "empty")
    bad = tmp_path / "bad"
    bad.mkdir()
    (bad / "manifest.json").write_text(json.dumps({"shards": ["shard_00000.npz", "shard_00009.npz"]}))
    (bad / "shard_00000.npz").write_bytes((data_dir / "shard_00000.npz").read_bytes())
    with pytest.raises(ValueError, match="missing.*shard_00009"):
        DemoDataset(bad)
    with np.load(data_dir / "shard_00000.npz") as z:
        arrays = {k: z[k] for k in z.files}
    arrays["obstacles"] = arrays["obstacles"][:, :8]
    shape_dir = tmp_path / "shape"
    shape_dir.mkdir()
    np.savez(shape_dir / "shard_00000.npz", **arrays)
    with pytest.raises(ValueError, match="obstacles has shape"):
        DemoDataset(tmp_path / "shape")
    with pytest.raises(ValueError, match="unknown arm"):
        DemoDataset(data_dir, arms=["neutral", "axes"])


def test_epoch_sampler_is_resumable():
    a = EpochSampler(np.arange(10), 3, seed=1)
    seq = [a.next() for _ in range(7)]
    b = EpochSampler(np.arange(10), 3, seed=1)
    for _ in range(4):
        b.next()
    c = EpochSampler(np.arange(10), 3, seed=1, **b.state())
    np.testing.assert_array_equal(np.concatenate([c.next() for _ in range(3)]), np.concatenate(seq[4:]))
    assert all(len(s) == 3 for s in seq) and len(set(np.concatenate(seq[:3]))) == 9  # drop_last, no repeats


# ---------------------------------------------------------------------------------------------- dropout, schedule
def test_structured_dropout_matches_the_paper():
    p = mask_probabilities("union", {"null": 0.1, "scene": 0.1, "axis": 0.05, "full": 0.6})
    np.testing.assert_allclose(p, [0.1, 0.1, 0.05, 0.05, 0.05, 0.05, 0.6])
    g = torch.Generator().manual_seed(0)
    scene, style = draw_masks(40_000, p, g)
    freq = {
        "null": float((~scene).float().mean()),
        "scene": float((scene & ~style.any(1)).float().mean()),
        "full": float(style.all(1).float().mean()),
        **{f"axis{i}": float((style[:, i] & (style.sum(1) == 1)).float().mean()) for i in range(4)},
    }
    assert abs(freq["null"] - 0.1) < 0.006 and abs(freq["scene"] - 0.1) < 0.006 and abs(freq["full"] - 0.6) < 0.01
    assert all(abs(freq[f"axis{i}"] - 0.05) < 0.005 for i in range(4))
    assert not torch.any(~scene & style.any(1))  # the null mask drops the style too
    pj = mask_probabilities("joint", {"null": 0.1, "scene": 0.1, "full": 0.8})
    assert pj[2:6].sum() == 0 and pj[-1] == pytest.approx(0.8)
    with pytest.raises(ValueError, match="sum to 1"):
        mask_probabilities("union", {"null": 0.1, "scene": 0.1, "axis": 0.1, "full": 0.6})


def test_lr_warmup_then_cosine():
    lr, lr_min = 2e-4, 1e-6
    f = [lr * lr_factor(s, 100, 1000, lr, lr_min) for s in (0, 49, 99, 100, 550, 1000, 2000)]
    assert f[0] == pytest.approx(2e-6) and f[1] == pytest.approx(1e-4) and f[2] == pytest.approx(lr)
    assert f[3] == pytest.approx(lr) and f[4] == pytest.approx((lr + lr_min) / 2) and f[5] == pytest.approx(lr_min)
    assert f[6] == pytest.approx(lr_min)


# ---------------------------------------------------------------------------------------------- training
def test_tiny_training_run_lowers_the_loss_and_ships_a_small_checkpoint(data_dir, tmp_path):
    cfg = make_cfg(data_dir, tmp_path / "run", "steps=150", "batch_size=32", "val_every=150", "save_every=150",
                   "log_every=25", "warmup_steps=20", "lr=2e-3", "ema_start=100", "ema_decay=0.9", *TINY_MODEL)
    last = train(cfg)
    rows = list(csv.DictReader(open(tmp_path / "run" / "val_log.csv")))
    assert [int(r["step"]) for r in rows] == [0, 150]
    assert float(rows[-1]["val_weighted"]) < 0.6 * float(rows[0]["val_weighted"])
    assert all(float(rows[-1][f"val_{n}"]) < float(rows[0][f"val_{n}"]) for n in MASK_NAMES)
    train_rows = list(csv.DictReader(open(tmp_path / "run" / "train_log.csv")))
    assert len(train_rows) == 6 and float(train_rows[-1]["steps_per_s"]) > 0
    ema = tmp_path / "run" / "ema.pt"
    assert ema.stat().st_size < 20e6
    ck = load_checkpoint(ema)
    assert ck.step == 150 and ck.cfg_mode == "union" and ck.config.channels == (16, 32)
    assert ck.meta["code_version"]["model_code_version"] >= 1
    assert "training_state" not in torch.load(ema, weights_only=True)
    out = GuidedSampler(ck, num_samples=2, ddim_steps=5, backend="torch", threads=1).sample(
        {"start": np.array([[0.8, 0]]), "goal": np.array([[4.0, 0]]), "obstacles": np.zeros((1, 10, 4)),
         "obstacle_mask": np.zeros((1, 10), bool), "map": np.zeros((1, 50, 50)), "has_map": np.zeros(1, bool)},
        np.zeros((1, 4)), seed=0)
    assert out.shape == (1, 2, 32, 2) and np.all(np.isfinite(out))
    assert last["val_weighted"] == pytest.approx(float(rows[-1]["val_weighted"]), rel=1e-4)


def test_resume_continues_exactly(data_dir, tmp_path):
    common = ["steps=12", "batch_size=16", "val_every=100", "save_every=100", "log_every=4", "warmup_steps=3",
              "ema_start=4", *TINY_MODEL]
    straight = Trainer(make_cfg(data_dir, tmp_path / "a", *common))
    straight.run()
    interrupted = Trainer(make_cfg(data_dir, tmp_path / "b", *common))
    for _ in range(5):
        interrupted.train_step()
    interrupted.save()
    resumed = Trainer(make_cfg(data_dir, tmp_path / "b", *common))
    assert resumed.step == 5
    resumed.run()
    for (k, a), b in zip(straight.ema.model.state_dict().items(), resumed.ema.model.state_dict().values()):
        torch.testing.assert_close(a, b, atol=1e-6, rtol=1e-5, msg=k)
    with pytest.raises(ValueError, match="different model config"):
        Trainer(make_cfg(data_dir, tmp_path / "b", *common, "sogudiff_model.time_embed_dim=48"))


def test_config_errors(data_dir, tmp_path):
    with pytest.raises(ValueError, match="data_dir is required"):
        with initialize_config_dir(config_dir=str(CONF), version_base="1.3"):
            Trainer(compose("train", overrides=[f"out_dir={tmp_path}"]))
    with pytest.raises(ValueError, match="cfg_mode"):
        Trainer(make_cfg(data_dir, tmp_path, "cfg_mode=peraxis"))
    with pytest.raises(ValueError, match="batch_size"):
        Trainer(make_cfg(data_dir, tmp_path, "batch_size=0"))


# ---------------------------------------------------------------------------------------------- style learning
@pytest.mark.slow
def test_style_steering_on_synthetic_data(data_dir, tmp_path):
    """After a short CPU run on the synthetic data, per-axis guidance moves the samples the right way:
    pass +1 ends to the right (-y) of pass -1, prox +1 keeps a larger lateral offset than prox -1, and
    yield +1 travels less far than yield -1."""
    cfg = make_cfg(data_dir, tmp_path / "style", "steps=1500", "batch_size=64", "val_every=1500", "save_every=1500",
                   "log_every=100", "warmup_steps=100", "lr=1e-3", "ema_start=500", "ema_decay=0.99")
    train(cfg)
    ck = load_checkpoint(tmp_path / "style" / "ema.pt")
    sampler = GuidedSampler(ck, num_samples=16, backend="fused", threads=1)
    mask = np.zeros((1, 10), bool)
    mask[0, 0] = True
    obst = np.zeros((1, 10, 4))
    obst[0, 0] = [2.1, 0.0, -0.5, 0.0]
    cond = {"start": np.array([[0.85, 0]]), "goal": np.array([[4.5, 0.0]]), "obstacles": obst, "obstacle_mask": mask,
            "map": np.zeros((1, 50, 50)), "has_map": np.zeros(1, bool)}

    def end(style):
        return sampler.sample(cond, np.array([style]), seed=1)[0, :, -1].mean(0)  # mean end point (x, y)

    right, left = end([0, 1, 0, 0])[1], end([0, -1, 0, 0])[1]
    close, far = end([-1, 0, 0, 0])[1], end([1, 0, 0, 0])[1]
    slow, fast = end([0, 0, 1, 0])[0], end([0, 0, -1, 0])[0]
    print(f"\nend y: pass +1 {right:.2f}, pass -1 {left:.2f} (data -0.6, +0.6); prox -1 {close:.2f}, prox +1 "
          f"{far:.2f} (data 0.07, 0.63); end x: yield +1 {slow:.2f}, yield -1 {fast:.2f} (data 0.99, 1.65)")
    assert right < left - 0.4, (right, left)
    assert far > close + 0.2, (far, close)
    assert slow < fast - 0.15, (slow, fast)


def test_style_sensitive_scenes_and_their_weight(data_dir, tmp_path):
    ds = DemoDataset(data_dir)
    flag = ds.style_sensitive_scenes(0.2)
    sid, style, mask = ds.arrays["scene_id"], ds.arrays["style"], ds.arrays["obstacle_mask"]
    for s in np.unique(sid):
        rows = sid == s
        assert flag[rows].all() or not flag[rows].any()  # a property of the scene
        has_ped = bool(mask[rows][:, 0].any())
        if not has_ped and (np.abs(style[rows][:, 2]) < 0.3).all():
            # a straight line under every style, up to 2 cm of noise and a yield slow-down of < 0.12 m
            assert not flag[rows].any()
        elif has_ped and (style[rows][:, 1] > 0.5).any():  # pass > 0.5 bends the path to -y, neutral 0.35 m to +y
            assert flag[rows].all()
    assert 0 < flag.mean() < 1
    with pytest.raises(ValueError, match="threshold"):
        ds.style_sensitive_scenes(0.0)
    plain = Trainer(make_cfg(data_dir, tmp_path / "a", *TINY_MODEL, "steps=1"))
    weighted = Trainer(make_cfg(data_dir, tmp_path / "b", *TINY_MODEL, "steps=1", "sensitive_scene_weight=3"))
    n_sensitive = int(flag[plain.train_idx].sum())
    assert len(plain.epoch_idx) == len(plain.train_idx)
    assert len(weighted.epoch_idx) == len(plain.train_idx) + 2 * n_sensitive
    assert set(weighted.epoch_idx.tolist()) == set(plain.train_idx.tolist())
