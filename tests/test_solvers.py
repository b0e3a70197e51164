"""The few-step sampler (DPM-Solver++ 2M): its coefficients against diffusers, known answers on data whose
score is exact, the backends against each other on fixed noise, and the paper sampler left as it was."""

import numpy as np
import pytest
import torch

from planners.sogudiff.model.diffusion import (alphas_cumprod, ddim_coefficients, sampler_schedule,
                                               sampler_timesteps)


def _run(schedule, eps_fn, x):
    """The sampler update of ``planners.sogudiff.model.diffusion`` with a model ``eps_fn(x, k)`` (float64)."""
    d_prev = None
    for k in range(len(schedule.timesteps)):
        e = eps_fn(x, k)
        d = (x - schedule.sigma[k] * e) / schedule.alpha[k]
        x_next = schedule.c_x[k] * x + schedule.c_eps[k] * e
        if schedule.c_d[k] != 0.0:
            x_next = x_next + schedule.c_d[k] * (d - d_prev)
        x, d_prev = x_next, d
    return x


@pytest.mark.parametrize("spacing,steps", [("matched", 10), ("matched", 5), ("leading", 8)])
def test_dpmpp_2m_matches_diffusers_step(spacing, steps):
    from diffusers import DPMSolverMultistepScheduler

    sched = sampler_schedule(alphas_cumprod(), steps, "dpmpp_2m", spacing)
    ref = DPMSolverMultistepScheduler(num_train_timesteps=100, beta_schedule="squaredcos_cap_v2",
                                      algorithm_type="dpmsolver++", solver_order=2, prediction_type="epsilon",
                                      final_sigmas_type="zero", lower_order_final=True)
    ref.set_timesteps(timesteps=[int(t) for t in sched.timesteps])
    g = torch.Generator().manual_seed(1)
    x = torch.randn(3, 2, 32, generator=g, dtype=torch.float64)
    eps = [torch.randn(3, 2, 32, generator=g, dtype=torch.float64) for _ in sched.timesteps]
    x_ref = x.clone()
    for k, t in enumerate(sched.timesteps):
        x_ref = ref.step(eps[k], int(t), x_ref).prev_sample
    ours = _run(sched, lambda _x, k: eps[k], x)
    torch.testing.assert_close(ours, x_ref, atol=1e-4, rtol=1e-4)  # diffusers steps in float32


def test_paper_sampler_schedule_is_ddim_leading():
    """The default schedule is DDIM's (checked against diffusers in test_sogudiff_model) with no multistep term;
    the matched grid at 20 steps is the same grid, and fewer steps start at the same timestep and end at 0."""
    abar = alphas_cumprod()
    s = sampler_schedule(abar, 20)
    ts, _, _ = ddim_coefficients(abar, 20)
    assert not s.multistep and not s.c_d.any() and list(s.timesteps) == list(range(95, -1, -5))
    assert list(sampler_timesteps(100, 20, "matched")) == list(ts)
    assert list(sampler_timesteps(100, 10, "matched")) == [95, 84, 74, 63, 53, 42, 32, 21, 11, 0]
    assert sampler_schedule(abar, 10, "dpmpp_2m", "matched").multistep


def test_bad_solver_settings_are_refused():
    abar = alphas_cumprod()
    with pytest.raises(ValueError, match="solver = 'euler'.*allowed"):
        sampler_schedule(abar, 10, "euler")
    with pytest.raises(ValueError, match="timestep_spacing = 'trailing'.*allowed"):
        sampler_schedule(abar, 10, "ddim", "trailing")
    with pytest.raises(ValueError, match="ddim_steps = 97"):
        sampler_timesteps(100, 97, "matched")


@pytest.mark.parametrize("solver,spacing", [("ddim", "leading"), ("ddim", "matched"), ("dpmpp_2m", "matched")])
def test_every_solver_lands_on_a_point_distribution(solver, spacing):
    """Data = one point x*: the exact noise prediction is (x - alpha x*) / sigma, and any consistent
    solver returns x* from any start in any number of steps."""
    sched = sampler_schedule(alphas_cumprod(), 6, solver, spacing)
    target = np.linspace(-1.0, 1.0, 64)
    x = np.random.default_rng(0).standard_normal(64)
    out = _run(sched, lambda x_, k: (x_ - sched.alpha[k] * target) / sched.sigma[k], x)
    np.testing.assert_allclose(out, target, atol=1e-9)


def test_dpmpp_2m_integrates_gaussian_data_better_than_ddim():
    """Data ~ N(0, s^2): the probability-flow ODE maps x_t to x_t * s / sqrt(alpha_t^2 s^2 + sigma_t^2) at
    t = 0 (clean).  With the exact score, DDIM's error halves with twice the steps (first order) and the
    second-order solver's shrinks faster and is well below DDIM's (at 20 and 40 steps: 0.062 / 0.016 against
    0.086 / 0.046 for s = 0.3; at 10 steps or fewer the grid is too coarse near t = 0 for the asymptotics)."""
    s2 = 0.3 ** 2
    abar = alphas_cumprod()
    x = np.random.default_rng(1).standard_normal(256)

    def err(solver, steps):
        sched = sampler_schedule(abar, steps, solver, "matched")
        exact = x * np.sqrt(s2) / np.sqrt(sched.alpha[0] ** 2 * s2 + sched.sigma[0] ** 2)
        out = _run(sched, lambda x_, k: sched.sigma[k] * x_ / (sched.alpha[k] ** 2 * s2 + sched.sigma[k] ** 2), x)
        return float(np.abs(out - exact).max())

    ddim20, ddim40, dpm20, dpm40 = err("ddim", 20), err("ddim", 40), err("dpmpp_2m", 20), err("dpmpp_2m", 40)
    assert 1.6 < ddim20 / ddim40 < 2.4
    assert dpm20 / dpm40 > 3.0 and dpm40 < ddim40 / 2


def _scenes(b=3):
    rng = np.random.default_rng(3)
    mask = np.zeros((b, 10), bool)
    mask[:, :4] = True
    return {"start": np.tile([0.6, 0.0], (b, 1)), "goal": rng.uniform(2, 6, (b, 2)),
            "obstacles": np.where(mask[..., None], rng.normal(0, 2, (b, 10, 4)), 0.0), "obstacle_mask": mask,
            "map": (rng.random((b, 50, 50)) > 0.9).astype(np.uint8), "has_map": np.ones(b, bool)}


def test_fused_and_torch_dpmpp_agree_on_fixed_noise():
    """The numba kernel and the eager graph run the same DPM-Solver++ 2M update: within 1e-4 m (float32
    rounding through 10 steps) on the shipped checkpoint."""
    from planners.sogudiff.planner import DEFAULT_CHECKPOINT
    from planners.sogudiff.runtime.sampler import GuidedSampler

    cond = _scenes()
    style = np.array([[0.5, 0, 0, 0], [0, -1, 0, 0], [0, 0, 1, 0.5]], np.float32)
    kw = dict(num_samples=3, ddim_steps=6, threads=1, solver="dpmpp_2m", timestep_spacing="matched")
    fused = GuidedSampler(str(DEFAULT_CHECKPOINT), backend="fused", **kw).sample(cond, style, seed=7)
    eager = GuidedSampler(str(DEFAULT_CHECKPOINT), backend="torch", **kw).sample(cond, style, seed=7)
    np.testing.assert_allclose(fused, eager, atol=1e-4)
    ddim = GuidedSampler(str(DEFAULT_CHECKPOINT), backend="fused", num_samples=3, ddim_steps=6, threads=1,
                         timestep_spacing="matched").sample(cond, style, seed=7)
    assert np.abs(fused - ddim).max() > 1e-3  # the correction term is applied


def test_sampler_and_planner_refuse_unsupported_solver_settings():
    from planners.sogudiff.planner import DEFAULT_CHECKPOINT, SoGuDiffPlanner
    from planners.sogudiff.runtime.sampler import GuidedSampler

    with pytest.raises(ValueError, match="bf16"):
        GuidedSampler(str(DEFAULT_CHECKPOINT), backend="bf16", solver="dpmpp_2m")
    with pytest.raises(ValueError, match="solver = 'rk4'"):
        SoGuDiffPlanner(solver="rk4")
    planner = SoGuDiffPlanner(solver="dpmpp_2m", timestep_spacing="matched", ddim_steps=10)
    assert planner.sampler.schedule.multistep and len(planner.sampler.schedule.timesteps) == 10


def test_fast_sampler_follows_the_paper_sampler_on_fixed_noise():
    """From the same noise on ``geometric_100`` scenes, the fast sampler's candidates (10 DPM-Solver++ 2M steps,
    matched grid) stay within 0.05 m of the paper sampler's (20 DDIM steps) on average over waypoints
    (0.022 m measured over 100 scenes and nine styles) and closer than 10 DDIM steps on diffusers' grid."""
    from bench.diagnostics.openloop import conditioning
    from envs.scenarios import get_scene
    from planners.sogudiff.planner import DEFAULT_CHECKPOINT
    from planners.sogudiff.runtime.sampler import GuidedSampler

    cond = conditioning([get_scene("geometric_100", i) for i in (0, 30, 55, 80)])
    style = np.array([[0, 0, 0, 0], [0, -1, 0, 0], [1, 0, 0, 0], [0, 0, 1, 0]], np.float32)

    def sample(**kw):
        return GuidedSampler(str(DEFAULT_CHECKPOINT), threads=1, **kw).sample(cond, style, seed=11)

    paper = sample()
    fast = sample(ddim_steps=10, solver="dpmpp_2m", timestep_spacing="matched")
    ddim10 = sample(ddim_steps=10)
    gap = np.linalg.norm(fast - paper, axis=-1).mean()
    assert gap < 0.05
    assert gap < np.linalg.norm(ddim10 - paper, axis=-1).mean()


def test_scene_threads_give_the_same_samples_bit_for_bit():
    """The fused runtime's scenes split over threads: every scene's samples equal those of one thread."""
    from planners.sogudiff.planner import DEFAULT_CHECKPOINT
    from planners.sogudiff.runtime.sampler import GuidedSampler

    cond = _scenes(5)
    style = np.tile(np.array([[0.5, -1.0, 0.0, 0.0]], np.float32), (5, 1))
    kw = dict(num_samples=3, ddim_steps=4, threads=1, solver="dpmpp_2m", timestep_spacing="matched")
    one = GuidedSampler(str(DEFAULT_CHECKPOINT), **kw).sample(cond, style, seed=3)
    for k in (2, 3, 8):
        many = GuidedSampler(str(DEFAULT_CHECKPOINT), scene_threads=k, **kw).sample(cond, style, seed=3)
        np.testing.assert_array_equal(many, one)
    with pytest.raises(ValueError, match="scene_threads = 0"):
        GuidedSampler(str(DEFAULT_CHECKPOINT), scene_threads=0)
