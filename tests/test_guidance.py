"""Per-axis and joint classifier-free guidance (paper eq. (2); planners/sogudiff/model/guidance.py)."""

from __future__ import annotations

import numpy as np
import pytest
import torch

from planners.sogudiff.model.guidance import (AXES, FULL, NULL, SCENE, VARIANTS, axis_weights, check_mode, combine,
                                        combine_eq2, guidance_coefficients, used_variants, validate_styles)
from planners.sogudiff.runtime.sampler import GuidedSampler

from tests.test_sogudiff_model import scene_batch, tiny_checkpoint, torch_cond


def test_variant_tables():
    assert [v.name for v in VARIANTS["per_axis"]] == ["null", "scene", "scene+prox", "scene+pass", "scene+yield",
                                                      "scene+group"]
    assert [v.name for v in VARIANTS["joint"]] == ["null", "scene", "full"]
    assert NULL.scene is False and SCENE.scene and not any(SCENE.style) and all(FULL.style)
    assert [v.style.index(True) for v in AXES] == [0, 1, 2, 3] and all(sum(v.style) == 1 for v in AXES)


@pytest.mark.parametrize("style, expected", [
    ([0, 0, 0, 0], [5, 5, 5, 5]),            # neutral: weights kept
    ([0, 0.7, 0, 0], [5, 5, 5, 5]),          # one active axis: 5 * 5/5
    ([0.3, -0.2, 0, 0], [2.5, 2.5, 2.5, 2.5]),  # two: 5 * 5/10
    ([1, -1, 0.5, 0.1], [1.25] * 4),         # four: 5 * 5/20
    ([5e-7, 0, 0, 0.4], [5, 5, 5, 5]),       # |s| <= 1e-6 is inactive
])
def test_weight_normalisation(style, expected):
    np.testing.assert_allclose(axis_weights(np.array([style]), 5.0, normalize=True)[0], expected)
    np.testing.assert_allclose(axis_weights(np.array([style]), 5.0, normalize=False)[0], [5, 5, 5, 5])


def test_weight_normalisation_with_per_axis_weights():
    w = axis_weights(np.array([[0.5, 0.5, 0, 0]]), [2.0, 4.0, 6.0, 8.0])
    np.testing.assert_allclose(w[0], np.array([2, 4, 6, 8]) * 5.0 / 6.0)  # mean 5, active sum 6
    assert w[0, :2].sum() == pytest.approx(5.0)


def test_cfg_combination_against_hand_computed_values():
    """A stub noise network with eps_null = 1, eps_S = 2, eps_{S+i} = 2 + (i+1), eps_all = 10."""
    eps_null, eps_scene, eps_axes, eps_all = 1.0, 2.0, [3.0, 4.0, 5.0, 6.0], 10.0
    per_axis = np.array([eps_null, eps_scene] + eps_axes)[None]   # [B=1, V=6]
    deltas = 1 + 2 + 3 + 4
    cases = [  # (style, w_s, expected eps_hat)
        ([0, 0.5, 0, 0], 1.0, 2 + 5 * deltas),            # one active axis: w = 5 each
        ([0.5, 0.5, 0, 0], 1.0, 2 + 2.5 * deltas),        # two: 2.5 each
        ([0.5, 0.5, -0.5, 1], 1.0, 2 + 1.25 * deltas),    # four: 1.25 each
        ([0, 0, 0, 0], 1.0, 2 + 5 * deltas),              # neutral: 5 each
        ([0, 0.5, 0, 0], 2.0, 1 + 2 * 1 + 5 * deltas),    # w_s = 2 brings in eps_null
    ]
    for style, w_s, expected in cases:
        coef = guidance_coefficients("per_axis", np.array([style]), scene_weight=w_s, style_weight=5.0)
        assert float(combine(per_axis, coef)[0]) == pytest.approx(expected)
        w = axis_weights(np.array([style]), 5.0)[0]
        assert combine_eq2(eps_null, eps_scene, eps_axes, w_s, w) == pytest.approx(expected)
    joint = np.array([[eps_null, eps_scene, eps_all]])
    coef = guidance_coefficients("joint", np.array([[0.3, 0, -1, 0]]), scene_weight=1.0, style_weight=5.0)
    assert float(combine(joint, coef)[0]) == pytest.approx(1 + 1 * (2 - 1) + 5 * (10 - 2))
    coef = guidance_coefficients("joint", np.zeros((1, 4)), scene_weight=1.5, style_weight=[1, 2, 3, 6])
    assert float(combine(joint, coef)[0]) == pytest.approx(1 + 1.5 * 1 + 3 * 8)


def test_combination_is_per_scene_and_works_on_tensors():
    style = np.array([[0, 1, 0, 0], [1, 1, 1, 1]])
    coef = guidance_coefficients("per_axis", style)
    eps = torch.randn(2, 6, 3, 2, 32)
    out = combine(eps, torch.as_tensor(coef, dtype=torch.float32))
    for b in range(2):
        w = axis_weights(style[b:b + 1])[0]
        ref = combine_eq2(eps[b, 0], eps[b, 1], [eps[b, 2 + i] for i in range(4)], 1.0, w)
        torch.testing.assert_close(out[b], ref, atol=1e-5, rtol=1e-5)


def test_null_variant_is_skipped_only_when_its_coefficient_vanishes():
    style = np.zeros((2, 4))
    assert used_variants(guidance_coefficients("per_axis", style, scene_weight=1.0)).tolist() == [1, 2, 3, 4, 5]
    assert used_variants(guidance_coefficients("per_axis", style, scene_weight=1.2)).tolist() == [0, 1, 2, 3, 4, 5]
    assert used_variants(guidance_coefficients("joint", style, scene_weight=1.0)).tolist() == [1, 2]
    assert used_variants(guidance_coefficients("joint", style, style_weight=0.0)).tolist() == [1]


@pytest.mark.parametrize("mode, w_s, style", [("per_axis", 1.0, [[0, 0.8, 0, 0], [0.4, 0, -0.5, 0]]),
                                              ("per_axis", 1.5, [[0, 0, 0, 0], [1, -1, 1, -1]]),
                                              ("joint", 2.0, [[0.2, 0.3, 0, 0], [0, 0, 0, -1]])])
def test_batched_sampler_step_equals_separate_forward_passes(mode, w_s, style):
    """One DDIM step of the sampler (all variants in one batched pass) equals eq. (2) assembled from
    one forward pass per variant, followed by the DDIM update."""
    ck = tiny_checkpoint(seed=21)
    style = np.array(style, dtype=float)
    cond = scene_batch(2)
    sampler = GuidedSampler(ck, num_samples=3, ddim_steps=1, mode=mode, scene_weight=w_s, backend="torch", threads=1)
    out = sampler.sample(cond, style, seed=4)  # [B, N, 32, 2]
    x = torch.from_numpy(sampler._noise(2, 4))  # [B*N, 2, 32]
    t = int(sampler.timesteps[0])
    c = torch_cond(cond)
    rep = {k: v.repeat_interleave(3, dim=0) for k, v in c.items()}
    eps = []
    with torch.no_grad():
        for v in VARIANTS[mode]:
            eps.append(ck.model(x, torch.full((6,), t), rep, torch.as_tensor(style, dtype=torch.float32)
                                .repeat_interleave(3, 0), torch.full((6,), v.scene),
                                torch.tensor([v.style] * 6)).reshape(2, 3, 2, 32))
    if mode == "per_axis":
        w = axis_weights(style, 5.0)
        hand = torch.stack([combine_eq2(eps[0][b], eps[1][b], [eps[2 + i][b] for i in range(4)], w_s, w[b])
                            for b in range(2)])
    else:
        hand = torch.stack([eps[0][b] + w_s * (eps[1][b] - eps[0][b]) + 5.0 * (eps[2][b] - eps[1][b])
                            for b in range(2)])
    x_next = sampler.c_x[0] * x.reshape(2, 3, 2, 32) + sampler.c_eps[0] * hand
    np.testing.assert_allclose(out, x_next.numpy().transpose(0, 1, 3, 2), atol=1e-4)


def test_mode_checks():
    check_mode("per_axis", "union")
    check_mode("joint", "union")
    check_mode("joint", "joint")
    with pytest.raises(ValueError, match="cfg_mode='joint'.*mode='per_axis'"):
        check_mode("per_axis", "joint")
    with pytest.raises(ValueError, match="mode = 'both'"):
        check_mode("both", "union")
    with pytest.raises(ValueError, match="style_weight"):
        guidance_coefficients("per_axis", np.zeros((1, 4)), style_weight=[1, 2])
    with pytest.raises(ValueError, match="sum to 0"):
        axis_weights(np.array([[1, -1, 0, 0]]), [1.0, -1.0, 3.0, 4.0])


def test_style_validation():
    assert validate_styles([0.1, 0, 0, 0]).shape == (1, 4)
    with pytest.raises(ValueError, match="expected 4 values"):
        validate_styles([[0, 0, 0]])
    with pytest.raises(ValueError, match=r"style\[1\]\.group"):
        validate_styles([[0, 0, 0, 0], [0, 0, 0, -1.01]])
    with pytest.raises(ValueError, match="expected 2 rows"):
        validate_styles(np.zeros((3, 4)), batch=2)
