"""SoGuDiff network, DDIM sampling, fast runtime and checkpoint format (planners/sogudiff/model/ and
planners/sogudiff/runtime/)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import torch
import yaml

from planners.sogudiff.data.dataset import NormStats
from planners.sogudiff.model.diffusion import (alphas_cumprod, ddim_coefficients, ddim_scheduler, ddim_timesteps,
                                               q_sample, train_scheduler)
from planners.sogudiff.model.network import MODEL_CODE_VERSION, ModelConfig, SoGuDiffModel
from planners.sogudiff.model.checkpoint import SoGuDiffCheckpoint, checkpoint_dict, load_checkpoint, save_checkpoint
from planners.sogudiff.runtime.sampler import GuidedSampler

CONF = Path(__file__).resolve().parents[1] / "conf" / "sogudiff_model"
TINY = dict(name="tiny", token_dim=32, encoder_ff=64, map_channels=(8, 16), channels=(16, 32), attention_levels=(1,),
            up_attention_levels=(0, 1), time_embed_dim=32, time_freq_dim=16)


def tiny_model(seed=0, **kw) -> SoGuDiffModel:
    torch.manual_seed(seed)
    return SoGuDiffModel(ModelConfig(**{**TINY, **kw})).eval()


def tiny_checkpoint(seed=0, cfg_mode="union", **kw) -> SoGuDiffCheckpoint:
    model = tiny_model(seed, **kw)
    return SoGuDiffCheckpoint(model=model, config=model.cfg, norm_stats=NormStats.identity(), cfg_mode=cfg_mode,
                              alphas_cumprod=alphas_cumprod())


def scene_batch(b=2, seed=0, peds=3, with_map=True) -> dict:
    rng = np.random.default_rng(seed)
    mask = np.zeros((b, 10), bool)
    mask[:, :peds] = True
    obstacles = np.where(mask[..., None], rng.normal(size=(b, 10, 4)), 0.0).astype(np.float32)
    return {"start": rng.uniform(0, 1, (b, 2)).astype(np.float32),
            "goal": rng.uniform(-4, 4, (b, 2)).astype(np.float32),
            "obstacles": obstacles, "obstacle_mask": mask, "map": (rng.random((b, 50, 50)) > 0.8).astype(np.uint8),
            "has_map": np.full(b, with_map)}


def torch_cond(cond: dict) -> dict:
    return {k: torch.as_tensor(np.asarray(v, dtype=np.float32 if np.asarray(v).dtype.kind in "fu" else bool))
            for k, v in cond.items()}


def eps(model, x, t, cond, style, scene_keep, style_keep):
    with torch.no_grad():
        return model(x, t, torch_cond(cond), torch.as_tensor(style, dtype=torch.float32),
                     torch.as_tensor(scene_keep), torch.as_tensor(style_keep))


# ---------------------------------------------------------------------------------------------- configs
def test_shipped_configs_build_and_paper_size_matches_the_paper():
    sizes = {}
    for name in ("default", "paper"):
        cfg = ModelConfig.from_dict(yaml.safe_load((CONF / f"{name}.yaml").read_text()))
        assert cfg.name == name and cfg.num_tokens == {"default": 32, "paper": 65}[name]
        sizes[name] = sum(p.numel() for p in SoGuDiffModel(cfg).parameters())
    assert 15e6 < sizes["paper"] < 30e6  # the paper's network: ~20 M trainable parameters
    assert sizes["default"] < 1.5e6


def test_dataclass_defaults_are_the_default_config():
    assert ModelConfig() == ModelConfig.from_dict(yaml.safe_load((CONF / "default.yaml").read_text()))


def test_config_errors_name_the_key():
    with pytest.raises(ValueError, match="unknown key.*widht"):
        ModelConfig.from_dict({"widht": 3})
    with pytest.raises(ValueError, match="attention_levels"):
        ModelConfig(channels=(32, 64), attention_levels=(2,))
    with pytest.raises(ValueError, match="patch"):
        ModelConfig(patch=3)
    with pytest.raises(ValueError, match="norm_groups"):
        ModelConfig(channels=(30, 60))


# ---------------------------------------------------------------------------------------------- shapes, masks
@pytest.mark.parametrize("kw", [{}, dict(skip_style="diffusers", skip_merge="concat", self_attention=True,
                                         feed_forward=True, transformer_proj=True, norm="group", patch=1,
                                         time_modulation="add", upsample_conv=True, mid_resnets=2, layers_per_block=2,
                                         attention_levels=(0, 1), up_attention_levels=None, attention_heads=2)])
def test_forward_shape(kw):
    model = tiny_model(**kw)
    b = 3
    x = torch.randn(b, 2, 32)
    out = eps(model, x, torch.tensor([0, 50, 99]), scene_batch(b), np.zeros((b, 4)), np.ones(b, bool),
              np.ones((b, 4), bool))
    assert out.shape == (b, 2, 32) and torch.isfinite(out).all()


def test_absent_pedestrian_slot_cannot_change_the_output():
    model = tiny_model(seed=1)
    cond = scene_batch(2, peds=3)
    x, t = torch.randn(2, 2, 32), torch.tensor([10, 80])
    args = (np.array([[0.5, 0, 0, 0], [0, -1, 0, 0.3]]), np.ones(2, bool), np.ones((2, 4), bool))
    ref = eps(model, x, t, cond, *args)
    junk = dict(cond)
    junk["obstacles"] = cond["obstacles"].copy()
    junk["obstacles"][:, 3:] = np.random.default_rng(5).normal(0, 50, (2, 7, 4))
    assert torch.equal(eps(model, x, t, junk, *args), ref)
    # a real pedestrian does change it
    moved = dict(cond)
    moved["obstacles"] = cond["obstacles"].copy()
    moved["obstacles"][:, 0, :2] += 1.0
    assert not torch.allclose(eps(model, x, t, moved, *args), ref, atol=1e-6)


def test_null_style_token_differs_from_style_value_zero():
    model = tiny_model(seed=2)
    cond = scene_batch(1)
    x, t = torch.randn(1, 2, 32), torch.tensor([40])
    zero_real = eps(model, x, t, cond, np.zeros((1, 4)), np.ones(1, bool), np.ones((1, 4), bool))
    dropped = eps(model, x, t, cond, np.zeros((1, 4)), np.ones(1, bool), np.zeros((1, 4), bool))
    assert (zero_real - dropped).abs().max() > 1e-4
    # a dropped axis ignores its value
    other = eps(model, x, t, cond, np.array([[0.9, -0.7, 0.2, 1.0]]), np.ones(1, bool), np.zeros((1, 4), bool))
    assert torch.equal(other, dropped)


def test_dropped_scene_ignores_the_scene_and_no_map_ignores_the_map():
    model = tiny_model(seed=3)
    x, t = torch.randn(2, 2, 32), torch.tensor([5, 60])
    a, b = scene_batch(2, seed=0), scene_batch(2, seed=9, peds=6)
    style = np.array([[0.2, 0, 0, 0], [0, 0, 0, 0]])
    keep_none, keep_all = np.zeros(2, bool), np.ones((2, 4), bool)
    assert torch.equal(eps(model, x, t, a, style, keep_none, keep_all), eps(model, x, t, b, style, keep_none, keep_all))
    no_map_a, no_map_b = dict(a, has_map=np.zeros(2, bool)), dict(a, has_map=np.zeros(2, bool))
    no_map_b["map"] = 1 - a["map"]
    on = np.ones(2, bool)
    assert torch.equal(eps(model, x, t, no_map_a, style, on, keep_all), eps(model, x, t, no_map_b, style, on, keep_all))
    with_map_b = dict(no_map_b, has_map=np.ones(2, bool))
    assert not torch.allclose(eps(model, x, t, dict(a), style, on, keep_all),
                              eps(model, x, t, with_map_b, style, on, keep_all))


def test_shared_prefix_and_grouped_attention_equal_one_forward_per_row():
    """The sampler's batched pass (prefix once per candidate, N candidates per token set) equals
    evaluating every (scene, variant, candidate) row on its own."""
    model = tiny_model(seed=4)
    s, v, n = 2, 3, 4
    cond = torch_cond(scene_batch(s))
    scene_keep = torch.tensor([False, True, True] * s)
    style_keep = torch.tensor([[False] * 4, [False] * 4, [True, False, False, False]] * s)
    style = torch.tensor([[0.7, 0, 0, 0]] * (s * v))
    index = torch.arange(s).repeat_interleave(v)
    x = torch.randn(s * n, 2, 32)
    with torch.no_grad():
        kv, bias = model.context_cache(cond, style, scene_keep, style_keep, index)
        tt = model.unet.time_cache(torch.tensor([35]))
        fast = model.unet(x, tt, kv, bias, variants=v, group=n)
        rows = torch.arange(s * v * n)
        scene_of, variant_of, cand_of = rows // (v * n), (rows // n) % v, rows % n
        per_row_cond = {k: val[scene_of] for k, val in cond.items()}
        vi = scene_of * v + variant_of
        slow = model(x[scene_of * n + cand_of], torch.full((s * v * n,), 35), per_row_cond, style[vi],
                     scene_keep[vi], style_keep[vi])
    torch.testing.assert_close(fast, slow, atol=2e-5, rtol=1e-4)


# ---------------------------------------------------------------------------------------------- diffusion
def test_ddim_coefficients_match_diffusers_step():
    sched = ddim_scheduler()
    sched.set_timesteps(20)
    abar = alphas_cumprod()
    ts, c_x, c_eps = ddim_coefficients(abar, 20)
    assert list(ts) == [int(t) for t in sched.timesteps] == list(range(95, -1, -5))
    g = torch.Generator().manual_seed(0)
    for j, t in enumerate(ts):
        x, e = torch.randn(3, 2, 32, generator=g, dtype=torch.float64), torch.randn(3, 2, 32, generator=g,
                                                                                      dtype=torch.float64)
        ref = sched.step(e, int(t), x, eta=0.0).prev_sample
        torch.testing.assert_close(c_x[j] * x + c_eps[j] * e, ref, atol=2e-6, rtol=1e-5)  # diffusers steps in float32
    assert ddim_timesteps(100, 10).tolist() == list(range(90, -1, -10))
    with pytest.raises(ValueError, match="ddim_steps"):
        ddim_timesteps(100, 0)


def test_training_schedule_is_cosine_and_q_sample_matches_add_noise():
    sched = train_scheduler()
    assert sched.config.beta_schedule == "squaredcos_cap_v2" and sched.config.num_train_timesteps == 100
    abar = torch.as_tensor(alphas_cumprod())
    # cosine schedule: abar_t ~ cos^2(((t+1)/K + s)/(1+s) pi/2) / cos^2(s/(1+s) pi/2), s = 0.008
    k, s_ = 100, 0.008

    def f(t):
        return np.cos(((t / k) + s_) / (1 + s_) * np.pi / 2) ** 2

    assert abs(float(abar[50]) - np.prod([1 - min(1 - f(i + 1) / f(i), 0.999) for i in range(51)])) < 1e-6  # float32
    x0, noise = torch.randn(4, 2, 32), torch.randn(4, 2, 32)
    t = torch.tensor([0, 17, 63, 99])
    torch.testing.assert_close(q_sample(x0, t, noise, abar.float()), sched.add_noise(x0, noise, t),
                               atol=1e-6, rtol=1e-5)


def test_guided_sampler_equals_a_diffusers_ddim_loop():
    """Scene-only guidance (joint mode, w = 0): the fused loop equals diffusers' DDIMScheduler loop."""
    ck = tiny_checkpoint(seed=5)
    cond, style = scene_batch(1), np.zeros((1, 4))
    sampler = GuidedSampler(ck, num_samples=3, mode="joint", style_weight=0.0, backend="torch", threads=1)
    out = sampler.sample(cond, style, seed=11)
    x = torch.from_numpy(sampler._noise(1, 11)).double()
    sched = ddim_scheduler()
    sched.set_timesteps(20)
    c = torch_cond(cond)
    for t in sched.timesteps:
        c3 = {k: v.repeat(3, *[1] * (v.dim() - 1)) for k, v in c.items()}
        e = eps(ck.model, x.float(), torch.full((3,), int(t)), c3, np.zeros((3, 4)), np.ones(3, bool),
                np.zeros((3, 4), bool))
        x = sched.step(e.double(), t, x, eta=0.0).prev_sample
    np.testing.assert_allclose(out[0], x.numpy().transpose(0, 2, 1), atol=1e-4)


def test_sampling_is_deterministic_for_a_seed_and_independent_of_batching():
    ck = tiny_checkpoint(seed=6)
    sampler = GuidedSampler(ck, num_samples=4, ddim_steps=5, backend="torch", threads=1)
    cond, style = scene_batch(2), np.array([[0.5, 0, 0, 0], [0, 0, -1, 0]])
    a = sampler.sample(cond, style, seed=3)
    assert a.shape == (2, 4, 32, 2) and a.dtype == np.float32
    np.testing.assert_array_equal(a, sampler.sample(cond, style, seed=3))
    assert np.abs(a - sampler.sample(cond, style, seed=4)).max() > 1e-3
    one = sampler.sample({k: v[1:] for k, v in cond.items()}, style[1:], seed=[[3, 1]])
    np.testing.assert_allclose(one[0], a[1], atol=2e-5)


def test_sample_rejects_bad_style_and_cond():
    sampler = GuidedSampler(tiny_checkpoint(), ddim_steps=2, backend="torch", threads=1)
    cond = scene_batch(1)
    with pytest.raises(ValueError, match="expected 4 values"):
        sampler.sample(cond, np.zeros((1, 3)), seed=0)
    with pytest.raises(ValueError, match=r"style\[0\]\.pass = .*1\.5.* outside"):
        sampler.sample(cond, np.array([[0, 1.5, 0, 0]]), seed=0)
    with pytest.raises(ValueError, match="missing key"):
        sampler.sample({k: v for k, v in cond.items() if k != "goal"}, np.zeros((1, 4)), seed=0)
    with pytest.raises(ValueError, match="obstacles"):
        sampler.sample(dict(cond, obstacles=np.zeros((1, 8, 4))), np.zeros((1, 4)), seed=0)
    with pytest.raises(ValueError, match="backend"):
        GuidedSampler(tiny_checkpoint(), backend="tensorrt")


@pytest.mark.parametrize("kw", [{}, dict(attention_heads=2, time_modulation="add", upsample_conv=True, mid_resnets=2,
                                         attention_levels=(0, 1), patch=1)])
def test_fused_runtime_matches_torch(kw):
    """The numba kernel (whole DDIM loop in one call) reproduces the torch path: max deviation below
    1e-4 of the trajectory scale (float32 and a polynomial exp with relative error < 2e-7)."""
    ck = tiny_checkpoint(seed=12, **kw)
    ck.norm_stats = NormStats(np.array([0.6, 0.0]), np.array([0.5, 0.3]), np.zeros(2), np.ones(2), np.ones(2),
                              np.full(2, 2.0), np.zeros(4), np.full(4, 1.5))
    cond, style = scene_batch(3), np.array([[0.3, -0.6, 0, 0], [0, 0, 0, 0], [1, 1, -1, -1]])
    for mode, w_s in (("per_axis", 1.0), ("per_axis", 1.5), ("joint", 1.0)):
        kw2 = dict(num_samples=4, ddim_steps=6, threads=1, mode=mode, scene_weight=w_s)
        ref = GuidedSampler(ck, backend="torch", **kw2).sample(cond, style, seed=5)
        fast = GuidedSampler(ck, backend="fused", **kw2).sample(cond, style, seed=5)
        assert fast.shape == ref.shape == (3, 4, 32, 2)
        np.testing.assert_allclose(fast, ref, atol=1e-4 * (1 + np.abs(ref).max()))


def test_fused_runtime_rejects_unsupported_configs():
    with pytest.raises(ValueError, match="backend='fused' does not support.*norm='group'.*use backend='torch'"):
        GuidedSampler(tiny_checkpoint(norm="group"), backend="fused")


def test_onnx_runtime_matches_torch():
    """The single-graph onnxruntime path reproduces the torch path (tolerance 1e-4 in normalised units
    per DDIM step count, i.e. well under a millimetre for trajectories of metres)."""
    pytest.importorskip("onnxruntime")
    ck = tiny_checkpoint(seed=7)
    cond, style = scene_batch(2), np.array([[0.3, -0.6, 0, 0], [0, 0, 0, 0]])
    kw = dict(num_samples=3, ddim_steps=4, threads=1)
    ref = GuidedSampler(ck, backend="torch", **kw).sample(cond, style, seed=2)
    fast = GuidedSampler(ck, backend="onnx", **kw).sample(cond, style, seed=2)
    assert fast.shape == ref.shape == (2, 3, 32, 2)
    np.testing.assert_allclose(fast, ref, atol=1e-4 * (1 + np.abs(ref).max()))


# ---------------------------------------------------------------------------------------------- checkpoints
def _save(ck: SoGuDiffCheckpoint, path: Path, **kw) -> Path:
    obj = checkpoint_dict(ck.model.state_dict(), ck.config, ck.norm_stats, ck.cfg_mode, ck.alphas_cumprod, step=7)
    obj.update(kw)
    save_checkpoint(obj, path)
    return path


def test_checkpoint_round_trip_gives_identical_samples(tmp_path):
    ck = tiny_checkpoint(seed=8)
    ck.norm_stats = NormStats(np.array([0.5, 0.0]), np.array([0.4, 0.2]), np.zeros(2), np.ones(2), np.ones(2),
                              np.full(2, 2.0), np.zeros(4), np.full(4, 1.5))
    path = _save(ck, tmp_path / "ema.pt")
    loaded = load_checkpoint(path)
    assert loaded.step == 7 and loaded.cfg_mode == "union" and loaded.config == ck.config
    assert path.stat().st_size < 20e6
    cond, style = scene_batch(2), np.array([[0, 0.8, 0, 0], [0.1, 0, 0, -0.4]])
    kw = dict(num_samples=3, ddim_steps=5, backend="torch", threads=1)
    np.testing.assert_array_equal(GuidedSampler(ck, **kw).sample(cond, style, seed=1),
                                  GuidedSampler(str(path), **kw).sample(cond, style, seed=1))


def test_checkpoint_errors(tmp_path):
    with pytest.raises(FileNotFoundError, match="not found"):
        load_checkpoint(tmp_path / "missing.pt")
    ck = tiny_checkpoint()
    old = _save(ck, tmp_path / "old.pt", code_version={"model_code_version": MODEL_CODE_VERSION - 1})
    with pytest.raises(ValueError, match="code version"):
        load_checkpoint(old)
    cfg = ck.config.to_dict()
    bad = _save(ck, tmp_path / "bad.pt", model_config={**cfg, "channels": [16, 48]})
    with pytest.raises(ValueError, match="do not match"):
        load_checkpoint(bad)
    unknown = _save(ck, tmp_path / "unknown.pt", model_config={**cfg, "colour": "red"})
    with pytest.raises(ValueError, match="model_config does not match this code"):
        load_checkpoint(unknown)
    (tmp_path / "junk.pt").write_bytes(b"not a checkpoint")
    with pytest.raises(ValueError, match="not a readable"):
        load_checkpoint(tmp_path / "junk.pt")
    joint = _save(tiny_checkpoint(cfg_mode="joint"), tmp_path / "joint.pt")
    with pytest.raises(ValueError, match="cfg_mode='joint'.*mode='per_axis'.*use mode='joint'"):
        GuidedSampler(str(joint), backend="torch")
    GuidedSampler(str(joint), mode="joint", backend="torch")  # supported
