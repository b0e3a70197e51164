"""The SoGuDiff sampling expert: control-sequence pool, filter, pre-sort, seeds, MPPI, modes.

Paper Sec. IV-D ("a planner that samples a large set of candidate trajectories and
selects, for each scene and style vector, those minimizing a weighted multi-term
social and goal cost ... retaining several distinct low-cost candidates");
the paper's algorithm and numbers; the objective is
:mod:`planners.sogudiff.expert.cost`.

Per scene (style independent):

1. goal field (FMM geodesic on the map crop, Euclidean without one);
2. phase-1 control pool: i.i.d. uniform sequences, smooth AR(1) sequences,
   soft-start AR(1) sequences (first steps scaled by 0.2) and one braking sequence;
3. cheap filter: clearance >= 0.25 m to the map and >= 0.5 m to every pedestrian
   at all plan steps;
4. stratified pre-sort: the feasible sequences whose endpoints are closest to the
   (sub)goal, plus random others, plus the braking sequence (always kept).

Per style:

5. score the pre-sorted pool with the full objective;
6. seeds: walk the feasible candidates in cost order and keep one whenever its
   feature ``[end xy, mid xy]`` is at least ``seed_sep`` from every seed kept so far
   (a farthest-point style selection with a minimum separation);
7. MPPI from every seed (all seeds batched): Gaussian noise on (a, alpha), sample 0
   noise-free, samples clipped to the bounds; elites = top ``elite_frac`` of the
   finite-cost samples (at least ``min_elites``) weighted by
   ``exp(-(c - mean c) / std c)``; the new mean is their weighted average; the
   noise decays geometrically; the best sample ever seen is kept per seed;
8. modes: the refined results and the braking sequence within ``mode_tol`` of the
   best cost, thinned by the same separation rule (``mode_sep``) to ``n_modes``.

The best mode is index 0.  ``stopping_optimal`` is set when the braking sequence
wins or nothing is feasible; in the latter case the braking sequence is the only
mode (cost +inf) - ``plan`` never raises on a hard scene.

Determinism: every random draw comes from a numpy Generator seeded with
``(expert seed, rng_seed)`` for the per-scene pool and with
``(expert seed, rng_seed, crc32(style))`` for the per-style MPPI, so
``plan(style)`` equals ``plan_styles([..., style, ...])`` for that style.
"""

from __future__ import annotations

import dataclasses
import math
import time
import zlib
from dataclasses import dataclass, field
from typing import Sequence

import numpy as np

from planners.base import validate_style
from planners.sogudiff.expert import cost as C
from planners.sogudiff.expert import fields

__all__ = ["ExpertBudget", "BUDGETS", "get_budget", "Mode", "ExpertResult", "SamplingExpert", "brake_controls",
           "control_pool", "warmup"]


@dataclass(frozen=True)
class ExpertBudget:
    """Sizes and constants of the sampling expert."""

    n_uniform: int = 4096  #: i.i.d. uniform control sequences in the pool
    n_ar: int = 12288  #: smooth AR(1) sequences
    n_soft: int = 2048  #: soft-start AR(1) sequences
    n_presort: int = 4096  #: pool size after the stratified pre-sort (brake included)
    presort_goal_frac: float = 0.5  #: share of the pre-sort taken by endpoint distance to the subgoal
    n_seeds: int = 8
    seed_sep: float = 0.4  #: [m] minimum seed separation in [end xy, mid xy]
    n_iters: int = 12
    n_samples: int = 2048  #: MPPI samples per seed and iteration (sample 0 = the mean)
    noise: tuple = (0.8, 2.0)  #: initial sigma of (a, alpha)
    decay: float = 0.92  #: noise decay per iteration
    elite_frac: float = 0.10
    min_elites: int = 2
    mode_tol: float = 0.10  #: modes are within best cost + mode_tol
    mode_sep: float = 0.5  #: [m] minimum mode separation
    n_modes: int = 3
    ar_tau: tuple = (6.0, 4.0)  #: AR(1) time constants of (a, alpha) in steps; rho = exp(-1/tau)
    ar_scale: tuple = (0.3, 1.0)  #: AR(1) amplitude ~ U(lo, hi) * max
    ar_offset: float = 0.2  #: AR(1) offset ~ U(-off, off) * max
    soft_steps: int = 4
    soft_scale: float = 0.2

    def __post_init__(self):
        ints = {"n_uniform": 0, "n_ar": 0, "n_soft": 0, "n_presort": 1, "n_seeds": 1, "n_iters": 0,
                "n_samples": 1, "min_elites": 1, "n_modes": 1, "soft_steps": 0}
        for name, lo in ints.items():
            v = getattr(self, name)
            if isinstance(v, bool) or not isinstance(v, (int, np.integer)) or v < lo:
                raise ValueError(f"ExpertBudget.{name} = {v!r}; must be an integer >= {lo}")
        unit = {"presort_goal_frac": (0.0, 1.0), "decay": (0.0, 1.0), "elite_frac": (0.0, 1.0),
                "soft_scale": (0.0, 1.0), "ar_offset": (0.0, 1.0)}
        for name, (lo, hi) in unit.items():
            v = float(getattr(self, name))
            if not (lo <= v <= hi):
                raise ValueError(f"ExpertBudget.{name} = {v!r}; must be in [{lo}, {hi}]")
        for name in ("seed_sep", "mode_sep", "mode_tol"):
            v = float(getattr(self, name))
            if not (np.isfinite(v) and v >= 0):
                raise ValueError(f"ExpertBudget.{name} = {v!r}; must be finite and >= 0")
        for name in ("noise", "ar_tau", "ar_scale"):
            v = tuple(float(x) for x in getattr(self, name))
            if len(v) != 2 or not all(np.isfinite(v)) or min(v) < 0:
                raise ValueError(f"ExpertBudget.{name} = {getattr(self, name)!r}; must be two finite values >= 0")
            object.__setattr__(self, name, v)
        if min(self.ar_tau) <= 0:
            raise ValueError(f"ExpertBudget.ar_tau = {self.ar_tau!r}; time constants must be > 0")
        if self.ar_scale[0] > self.ar_scale[1] or self.ar_scale[1] > 1.0:
            raise ValueError(f"ExpertBudget.ar_scale = {self.ar_scale!r}; must satisfy 0 <= lo <= hi <= 1")
        if self.n_uniform + self.n_ar + self.n_soft < 1:
            raise ValueError("ExpertBudget: the pool needs at least one sequence besides the brake "
                             "(n_uniform + n_ar + n_soft >= 1)")

    @property
    def n_pool(self) -> int:
        """Pool size including the braking sequence."""
        return self.n_uniform + self.n_ar + self.n_soft + 1

    @property
    def n_rollouts(self) -> int:
        """Rollouts per (scene, style) when every seed is found: pool + seeds x iterations x samples."""
        return self.n_pool + self.n_seeds * self.n_iters * self.n_samples


BUDGETS = {
    # the paper's budget: 18,433-sequence pool, pre-sort to 4096, 8 seeds x 12 iterations x 2048 samples
    # (about 197k MPPI rollouts per style); n_modes = 4 as in the released generation command.
    "paper": ExpertBudget(n_modes=4),
    # sized for one core of this project's 2-core Xeon: median <= 0.1 s per (scene, style)
    # on the geometric style scenes (see the report / expert_check).
    # (1024-sequence pool, pre-sort 512, 6 seeds x 12 iterations x 128 samples = 9216 MPPI rollouts);
    # keeps >= 90 % of the paper budget's style effects in expert_check.
    "default": ExpertBudget(n_uniform=256, n_ar=640, n_soft=127, n_presort=512, n_seeds=6, n_iters=12,
                            n_samples=128, n_modes=3),
}


def get_budget(name) -> ExpertBudget:
    """The named budget; an ExpertBudget passes through.  Unknown key -> ValueError listing the allowed ones."""
    if isinstance(name, ExpertBudget):
        return name
    if not isinstance(name, str) or name not in BUDGETS:
        raise ValueError(f"budget = {name!r} is not known; allowed: {sorted(BUDGETS)} (or an ExpertBudget)")
    return BUDGETS[name]


@dataclass(frozen=True)
class Mode:
    """One demonstration mode: ``traj_full [32, 5]`` = states 0..31 (index 0 = x0), ``controls [32, 2]``."""

    traj_full: np.ndarray
    controls: np.ndarray
    cost: float
    terms: dict
    final_state: np.ndarray  # state at plan step 32 (not in traj_full)
    is_brake: bool = False

    @property
    def traj_xy(self) -> np.ndarray:
        return self.traj_full[:, :2]


@dataclass(frozen=True)
class ExpertResult:
    """The expert's answer for one (scene, style); ``modes[best]`` is the lowest-cost mode (best = 0)."""

    modes: list
    best: int
    stopping_optimal: bool
    style: np.ndarray
    subgoal: np.ndarray
    n_pool_feasible: int
    n_seeds: int
    timings: dict = field(default_factory=dict)

    @property
    def best_mode(self) -> Mode:
        return self.modes[self.best]


# --------------------------------------------------------------------------------------
# control sequences
# --------------------------------------------------------------------------------------
_U_MAX = np.array([C.A_MAX, C.ALPHA_MAX])


def brake_controls(v0: float, w0: float, horizon: int = C.HORIZON, dt: float = C.DT) -> np.ndarray:
    """The braking sequence ``[H, 2]``: full deceleration (a = -1.5, v clipped at 0) and alpha driving omega to 0.

    (The paper's brake is a = -1.5 for 4 steps then 0 with alpha = 0; that only
    removes 0.3 m/s, so we brake to a full stop and also stop turning.)
    """
    u = np.zeros((horizon, 2))
    u[:, 0] = -C.A_MAX
    w = float(w0)
    for t in range(horizon):
        al = min(max(-w / dt, -C.ALPHA_MAX), C.ALPHA_MAX)
        u[t, 1] = al
        w = w + al * dt
    return u


def _ar1(rng: np.random.Generator, n: int, horizon: int, taus) -> np.ndarray:
    """Unit-variance AR(1) noise [n, H, 2], rho = exp(-1/tau) per channel, innovations sqrt(1 - rho^2)."""
    rho = np.exp(-1.0 / np.asarray(taus, dtype=np.float64))
    innov = np.sqrt(1.0 - rho ** 2)
    eps = rng.standard_normal((n, horizon, 2))
    x = np.empty_like(eps)
    x[:, 0] = eps[:, 0]
    for t in range(1, horizon):
        x[:, t] = rho * x[:, t - 1] + innov * eps[:, t]
    return x


def _smooth(rng: np.random.Generator, n: int, budget: ExpertBudget, horizon: int) -> np.ndarray:
    """Smooth sequences: AR(1), standardised per sequence, scaled by U(lo, hi) max, offset U(+-off) max, clipped."""
    if n == 0:
        return np.zeros((0, horizon, 2))
    x = _ar1(rng, n, horizon, budget.ar_tau)
    x = (x - x.mean(axis=1, keepdims=True)) / np.maximum(x.std(axis=1, keepdims=True), 1e-9)
    scale = rng.uniform(budget.ar_scale[0], budget.ar_scale[1], (n, 1, 2)) * _U_MAX
    offset = rng.uniform(-budget.ar_offset, budget.ar_offset, (n, 1, 2)) * _U_MAX
    return _clip_controls(x * scale + offset)


def control_pool(budget: ExpertBudget, rng: np.random.Generator, v0: float, w0: float,
                 horizon: int = C.HORIZON) -> np.ndarray:
    """Phase-1 pool ``[n_pool, H, 2]``: uniform, AR(1), soft-start AR(1), and the brake as the last row."""
    uni = rng.uniform(-1.0, 1.0, (budget.n_uniform, horizon, 2)) * _U_MAX
    ar = _smooth(rng, budget.n_ar, budget, horizon)
    soft = _smooth(rng, budget.n_soft, budget, horizon)
    soft[:, :budget.soft_steps] *= budget.soft_scale
    return np.concatenate([uni, ar, soft, brake_controls(v0, w0, horizon)[None]], axis=0)


def _clip_controls(u: np.ndarray) -> np.ndarray:
    """Clip controls [..., 2] in place to |a| <= A_MAX, |alpha| <= ALPHA_MAX."""
    np.clip(u[..., 0], -C.A_MAX, C.A_MAX, out=u[..., 0])
    np.clip(u[..., 1], -C.ALPHA_MAX, C.ALPHA_MAX, out=u[..., 1])
    return u


def _features(states: np.ndarray) -> np.ndarray:
    """Selection feature [end xy, mid xy] of states [B, H, 5]."""
    H = states.shape[1]
    return np.concatenate([states[:, -1, :2], states[:, H // 2 - 1, :2]], axis=1)


def _separated(order: np.ndarray, feats: np.ndarray, sep: float, k: int) -> list:
    """Walk ``order`` (best first) and keep an index when it is >= sep from all kept ones, up to k."""
    if len(order) == 0:
        return []
    F = feats[order]
    mind = np.full(len(order), np.inf)
    chosen = []
    for _ in range(k):
        ok = np.flatnonzero(mind >= sep)
        if len(ok) == 0:
            break
        i = ok[0]
        chosen.append(int(order[i]))
        mind = np.minimum(mind, np.linalg.norm(F - F[i], axis=1))
        mind[i] = -1.0
    return chosen


def _check_scalar(name, value, lo, hi, tol=1e-6) -> float:
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise ValueError(f"{name} = {value!r} is not a number") from None
    if not np.isfinite(v) or v < lo - tol or v > hi + tol:
        raise ValueError(f"{name} = {value!r} is outside the allowed range [{lo:.4g}, {hi:.4g}]")
    return min(max(v, lo), hi)


class SamplingExpert:
    """The SoGuDiff demonstration expert; see the module docstring for the algorithm.

    ``budget`` is a key of :data:`BUDGETS` ("paper", "default") or an
    :class:`ExpertBudget`; ``seed`` is the expert's base seed.
    """

    def __init__(self, budget="default", seed: int = 0):
        self.budget = get_budget(budget)
        if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or seed < 0:
            raise ValueError(f"seed = {seed!r}; must be a non-negative integer")
        self.seed = int(seed)

    # -- public API -----------------------------------------------------------------
    def plan(self, v0, w0, goal_ego, peds_ego=None, occupancy_ego=None, style=(0, 0, 0, 0),
             rng_seed: int = 0, *, ped_mask=None) -> ExpertResult:
        """Plan for one (scene, style), everything in the ego frame (robot at the origin heading +x).

        v0 in [0, 1] m/s, w0 in [-pi, pi] rad/s; ``goal_ego (2,)``; ``peds_ego [M, 4]``
        (x, y, vx, vy) or None; ``ped_mask [M]`` (optional) keeps only the True rows -
        pass it with zero-padded arrays such as ``Observation.ego_pedestrians()``, since a
        zero row is a person standing on the robot; ``occupancy_ego [50, 50]`` (0.2 m
        cells, convention of :mod:`planners.sogudiff.expert.cost`) or None; ``style`` 4 values
        in [-1, 1].
        """
        return self.plan_styles(v0, w0, goal_ego, peds_ego, occupancy_ego, [style], rng_seed, ped_mask=ped_mask)[0]

    def plan_styles(self, v0, w0, goal_ego, peds_ego=None, occupancy_ego=None, styles: Sequence = ((0, 0, 0, 0),),
                    rng_seed: int = 0, *, ped_mask=None) -> list:
        """:meth:`plan` for several styles of one scene, sharing the style-independent work."""
        t_start = time.perf_counter()
        v0 = _check_scalar("v0", v0, 0.0, C.V_MAX)
        w0 = _check_scalar("w0", w0, -C.W_MAX, C.W_MAX)
        goal = np.asarray(goal_ego, dtype=np.float64).reshape(-1)
        if goal.shape != (2,) or not np.all(np.isfinite(goal)):
            raise ValueError(f"goal_ego: expected 2 finite values, got {np.asarray(goal_ego).tolist()!r}")
        if ped_mask is not None:
            raw = np.zeros((0, 4)) if peds_ego is None else np.asarray(peds_ego, dtype=np.float64)
            mask = np.asarray(ped_mask).reshape(-1)
            if raw.ndim != 2 or mask.shape != (raw.shape[0],):
                raise ValueError(f"ped_mask: expected shape ({raw.shape[0] if raw.ndim == 2 else '?'},) matching "
                                 f"peds_ego {raw.shape}, got {mask.shape}")
            peds_ego = raw[mask.astype(bool)]
        peds = fields.check_peds(peds_ego)
        if occupancy_ego is not None:
            occ = np.asarray(occupancy_ego)
            if occ.shape != (C.MAP_CELLS, C.MAP_CELLS):
                raise ValueError(f"occupancy_ego: expected shape ({C.MAP_CELLS}, {C.MAP_CELLS}) or None, "
                                 f"got {occ.shape}")
        styles = [validate_style(s, name=f"styles[{i}]") for i, s in enumerate(styles)]
        if len(styles) == 0:
            raise ValueError("styles: at least one style vector is required")
        if isinstance(rng_seed, bool) or not isinstance(rng_seed, (int, np.integer)) or rng_seed < 0:
            raise ValueError(f"rng_seed = {rng_seed!r}; must be a non-negative integer")
        b = self.budget
        x0 = np.array([0.0, 0.0, 0.0, v0, w0])
        timings = {}

        # per scene: goal field, pool, cheap filter, pre-sort
        t = time.perf_counter()
        gfield = fields.GoalField(goal, occupancy_ego, peds)
        timings["field"] = time.perf_counter() - t
        t = time.perf_counter()
        rng = np.random.default_rng([self.seed, int(rng_seed)])
        pool_u = control_pool(b, rng, v0, w0)
        pool_s = C.rollout(x0, pool_u)
        ok = C.min_ped_distance(pool_s, peds) >= C.D_SAFE
        if gfield.ego_map is not None:
            ok &= gfield.ego_map.clearance_at(pool_s[:, :, :2]).min(axis=1) >= C.MAP_CLEARANCE
        brake_idx = pool_u.shape[0] - 1
        cand = np.flatnonzero(ok[:brake_idx])
        n_feasible = int(ok.sum())
        end_d = gfield.distance(pool_s[cand, -1, :2])
        finite = np.isfinite(end_d)
        cand, end_d = cand[finite], end_d[finite]
        room = b.n_presort - 1
        if len(cand) > room:
            n_goal = int(round(room * b.presort_goal_frac))
            by_goal = cand[np.argsort(end_d, kind="stable")[:n_goal]]
            rest = np.setdiff1d(cand, by_goal)
            others = rng.choice(rest, size=room - n_goal, replace=False) if room > n_goal else rest[:0]
            cand = np.sort(np.concatenate([by_goal, others]))
        keep = np.concatenate([cand, [brake_idx]])
        pre_u, pre_s = pool_u[keep], pool_s[keep]
        timings["pool"] = time.perf_counter() - t
        t_scene = time.perf_counter() - t_start

        results = []
        for style in styles:
            results.append(self._plan_style(style, x0, peds, gfield, pre_u, pre_s, n_feasible, rng_seed,
                                            dict(timings, scene_total=t_scene)))
        return results

    # -- per style ------------------------------------------------------------------
    def _plan_style(self, style, x0, peds, gfield, pre_u, pre_s, n_feasible, rng_seed, timings) -> ExpertResult:
        t0 = time.perf_counter()
        b = self.budget
        H = pre_u.shape[1]
        crc = zlib.crc32(np.ascontiguousarray(style, dtype=np.float64).tobytes())
        rng = np.random.default_rng([self.seed, int(rng_seed), crc])
        evaluate = lambda S: C.evaluate(S, peds, style, gfield, x0)  # noqa: E731

        t = time.perf_counter()
        ev = evaluate(pre_s)
        cost = ev.total
        timings["score"] = time.perf_counter() - t
        brake_cost = float(cost[-1])

        t = time.perf_counter()
        fin = np.flatnonzero(np.isfinite(cost))
        order = fin[np.argsort(cost[fin], kind="stable")]
        feats = _features(pre_s)
        seeds = _separated(order, feats, b.seed_sep, b.n_seeds)
        timings["seeds"] = time.perf_counter() - t

        t = time.perf_counter()
        if seeds:
            ref_u, ref_c = self._mppi(pre_u[seeds], cost[seeds], x0, evaluate, rng)
        else:
            ref_u, ref_c = np.zeros((0, H, 2)), np.zeros(0)
        timings["mppi"] = time.perf_counter() - t

        t = time.perf_counter()
        # candidate modes: refined seeds plus the brake
        all_u = np.concatenate([ref_u, pre_u[-1:]], axis=0)
        all_c = np.concatenate([ref_c, [brake_cost]])
        all_s = C.rollout(x0, all_u)
        fin = np.flatnonzero(np.isfinite(all_c))
        brake_row = all_u.shape[0] - 1
        if len(fin) == 0:
            chosen = [brake_row]
            stopping = True
        else:
            order = fin[np.argsort(all_c[fin], kind="stable")]
            # the brake wins ties: stopping is optimal when nothing beats it
            if np.isfinite(brake_cost) and brake_cost <= all_c[order[0]]:
                order = np.concatenate([[brake_row], order[order != brake_row]])
            best_c = all_c[order[0]]
            order = order[all_c[order] <= best_c + b.mode_tol]
            chosen = _separated(order, _features(all_s), b.mode_sep, b.n_modes)
            stopping = chosen[0] == brake_row
        ev_modes = evaluate(all_s[chosen])
        modes = []
        for k, row in enumerate(chosen):
            traj = np.concatenate([x0[None], all_s[row, :-1]], axis=0)
            terms = {name: float(v[k]) for name, v in ev_modes.terms.items()}
            modes.append(Mode(traj_full=traj, controls=all_u[row].copy(), cost=float(all_c[row]), terms=terms,
                              final_state=all_s[row, -1].copy(), is_brake=(row == brake_row)))
        timings["modes"] = time.perf_counter() - t
        timings["style_total"] = time.perf_counter() - t0
        timings["total"] = timings["scene_total"] + timings["style_total"]
        return ExpertResult(modes=modes, best=0, stopping_optimal=bool(stopping), style=np.asarray(style),
                            subgoal=gfield.subgoal.copy(), n_pool_feasible=n_feasible, n_seeds=len(seeds),
                            timings=timings)

    def _mppi(self, seed_u, seed_c, x0, evaluate, rng):
        """MPPI refinement of all seeds at once; returns the best controls and cost ever seen per seed."""
        b = self.budget
        S, H = seed_u.shape[0], seed_u.shape[1]
        N = b.n_samples
        mean = seed_u.copy()
        best_u = seed_u.copy()
        best_c = seed_c.astype(np.float64).copy()
        sigma = np.array(b.noise, dtype=np.float64)
        for _ in range(b.n_iters):
            eps = rng.standard_normal((S, N, H, 2)) * sigma
            eps[:, 0] = 0.0
            U = mean[:, None] + eps
            _clip_controls(U)
            c = evaluate(C.rollout(x0, U.reshape(S * N, H, 2))).total.reshape(S, N)
            for s in range(S):
                cs = c[s]
                fin = np.flatnonzero(np.isfinite(cs))
                if len(fin) == 0:
                    continue
                k = min(len(fin), max(b.min_elites, int(math.ceil(b.elite_frac * len(fin)))))
                elite = fin[np.argpartition(cs[fin], k - 1)[:k]] if k < len(fin) else fin
                ce = cs[elite]
                std = ce.std()
                w = np.exp(-(ce - ce.mean()) / std) if std > 1e-12 else np.ones_like(ce)
                w /= w.sum()
                mean[s] = np.tensordot(w, U[s, elite], axes=1)
                i = int(elite[np.argmin(ce)])
                if cs[i] < best_c[s]:
                    best_c[s] = cs[i]
                    best_u[s] = U[s, i]
            sigma = sigma * b.decay
        return best_u, best_c


def warmup() -> float:
    """Compile (or load from the numba cache) every kernel on a tiny scene; returns the seconds it took."""
    t = time.perf_counter()
    tiny = dataclasses.replace(BUDGETS["default"], n_uniform=8, n_ar=8, n_soft=8, n_presort=16, n_seeds=2,
                               n_iters=1, n_samples=8)
    occ = np.zeros((C.MAP_CELLS, C.MAP_CELLS))
    occ[0, :] = 1
    SamplingExpert(tiny).plan(0.5, 0.0, [2.0, 0.0], [[2.0, 1.0, -0.5, 0.0], [2.0, 2.0, -0.5, 0.0]], occ,
                              (0.1, 0.1, 0.1, 0.1))
    return time.perf_counter() - t
