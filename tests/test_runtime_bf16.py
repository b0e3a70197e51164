"""The batched bfloat16 sampler (planners/sogudiff/runtime/bf16.py) against the float32 fused runtime."""

import numpy as np
import pytest

from envs.scenarios import get_scene
from envs.simulator import CrowdSim, SimConfig
from planners.sogudiff.planner import DEFAULT_CHECKPOINT, observation_conditioning
from planners.sogudiff.runtime.sampler import GuidedSampler
from planners.sogudiff.runtime.bf16 import check_compiler, padded_batch

CHECKPOINTS = DEFAULT_CHECKPOINT.parent
needs_checkpoint = pytest.mark.skipif(not DEFAULT_CHECKPOINT.exists(), reason="no shipped checkpoint")


def _has_compiler() -> bool:
    try:
        check_compiler()
        return True
    except RuntimeError:
        return False


needs_compiler = pytest.mark.skipif(not _has_compiler(), reason="no C++ compiler for torch.compile")


def _cond(num: int) -> dict:
    """Conditioning of the first observation of ``num`` random_crowd scenes."""
    return observation_conditioning([CrowdSim(get_scene("random_crowd", i), SimConfig()).observation()
                                     for i in range(num)])


def test_padded_batch_is_the_next_power_of_two():
    assert [padded_batch(b) for b in (1, 2, 3, 4, 5, 8, 9, 31, 32, 33)] == [1, 2, 4, 4, 8, 8, 16, 32, 32, 64]
    with pytest.raises(ValueError, match="batch"):
        padded_batch(0)


@needs_checkpoint
def test_missing_compiler_is_a_clear_error_before_sampling(monkeypatch):
    import planners.sogudiff.runtime.bf16 as rb

    monkeypatch.delenv("CXX", raising=False)
    monkeypatch.setattr(rb.shutil, "which", lambda name: None)
    with pytest.raises(RuntimeError, match="C\\+\\+ compiler.*backend='fused'"):
        GuidedSampler(str(DEFAULT_CHECKPOINT), backend="bf16")


@needs_checkpoint
@needs_compiler
def test_small_batches_run_the_fused_float32_runtime():
    cond, style = _cond(2), np.zeros((2, 4), np.float32)
    a = GuidedSampler(str(DEFAULT_CHECKPOINT), backend="bf16").sample(cond, style, seed=3)
    b = GuidedSampler(str(DEFAULT_CHECKPOINT), backend="fused").sample(cond, style, seed=3)
    np.testing.assert_array_equal(a, b)


@needs_checkpoint
@needs_compiler
def test_bf16_samples_follow_the_float32_ones_and_each_model_uses_its_own_weights():
    """B = 5 scenes (padded to 8, one compiled graph): the samples differ from float32 only by bfloat16
    rounding; a second checkpoint in the same process reuses the compiled graph with ITS weights."""
    cond = _cond(5)
    style = np.tile(np.array([0.5, 0.0, 0.0, 0.0], np.float32), (5, 1))
    out = {}
    for name in ("default", "pass"):
        ck = str(CHECKPOINTS / f"sogudiff_{name}.pt")
        h = GuidedSampler(ck, backend="bf16", threads=1).sample(cond, style, seed=7)
        f = GuidedSampler(ck, backend="fused").sample(cond, style, seed=7)
        assert h.shape == f.shape == (5, 5, 32, 2)
        err = np.linalg.norm(h - f, axis=-1)  # metres, per waypoint
        assert np.all(np.isfinite(h))
        assert np.median(err) < 0.02 and np.quantile(err, 0.95) < 0.25, (np.median(err), np.quantile(err, 0.95))
        out[name] = (h, f)
    own = np.median(np.linalg.norm(out["pass"][0] - out["pass"][1], axis=-1))
    other = np.median(np.linalg.norm(out["pass"][0] - out["default"][1], axis=-1))
    assert own < 0.6 * other, (own, other)
