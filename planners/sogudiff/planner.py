"""SoGuDiffPlanner: guided diffusion sampling -> candidate selection -> feasibility projection.

One control step (paper Sec. IV-B/IV-C), per episode:

1. robot-centric conditioning from the observation (start token = the carried-over
   (v0, omega0), ego-frame goal, the 10 nearest pedestrians with a mask, the local
   map crop);
2. ``num_samples`` candidates from the guided sampler
   (:class:`planners.sogudiff.runtime.sampler.GuidedSampler`: the paper's 20 DDIM steps, or with
   ``solver = dpmpp_2m`` fewer DPM-Solver++ steps; per-axis CFG of eq. (2) or
   joint CFG, all conditioning variants in one batched forward per denoising step);
3. the selector (:func:`planners.sogudiff.selector.select`);
4. the feasibility projection of eq. (3)
   (:class:`planners.sogudiff.projection.ocp.FeasibilityProjection`); if it is
   rejected, or anything upstream fails (NaN in the model output, empty candidate
   set, a solver exception), a controlled stop for that step, counted in the
   episode log - never an exception out of ``act``.  With ``retry_candidates = k``
   (0 by default, the paper's rule) up to k further candidates, in the selector's
   order, are projected before stopping; with ``evasive_stop`` (off by default) the
   braking reference of :func:`~planners.sogudiff.projection.ocp.braking_reference` is projected
   next and followed if accepted, so that the clearance constraints can steer the stop; with
   ``escape_headings = H`` (0 by default) a fan of H escape references is projected last and the
   plan that keeps farthest from the predicted obstacles is followed where it beats standing
   (:mod:`planners.sogudiff.projection.escape`); with ``goal_neutral_radius = R`` (0 by default, the
   paper) an episode within R metres of its goal samples with the neutral style, so that a style's
   bias in the ego frame cannot keep the robot turning on the spot beside its goal; with
   ``style_gate`` (off by default, the paper) the prox, pass and group axes are sampled at 0 in a step
   in which no pedestrian can come near enough for them to change the expert's plan
   (:mod:`planners.sogudiff.style_gate`);
5. the (v, omega) of the projected state at t = 0.25 s within the robot's limits.

``act_batch`` samples the candidates of all episodes in one model call (with ``backend = bf16``,
batches of 4 or more run the compiled bfloat16 sampler of :mod:`planners.sogudiff.runtime.bf16`; with
``scene_threads = k``, the fused runtime samples the batch's scenes on k threads).  The
style vector, per-axis weights, guidance mode, N and the sampler's steps can change during
an episode (:meth:`set_style`, :meth:`configure`).  Per-stage latencies are
reported through :meth:`step_info`; the plan and every candidate of the last step
are kept for plots (:meth:`last_plan`, :meth:`last_candidates`).
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Optional, Sequence

import numpy as np

from envs.types import Observation
from planners.base import Planner, PlannerMetadata, SceneInfo, validate_style
from planners.checkpoints import file_fingerprint

CHECKPOINT_DIR = Path(__file__).resolve().parent / "checkpoints"
DEFAULT_CHECKPOINT = CHECKPOINT_DIR / "sogudiff_default.pt"
GUIDANCE_MODES = ("per_axis", "joint")


@dataclass
class _EpisodeState:
    seed: int
    step: int = 0
    plan_world: Optional[np.ndarray] = None
    candidates_world: Optional[np.ndarray] = None
    info: dict = field(default_factory=dict)


def shipped_checkpoints() -> list[str]:
    """Names of the shipped checkpoints (``checkpoints/sogudiff_<name>.pt``)."""
    return sorted(p.stem[len("sogudiff_"):] for p in CHECKPOINT_DIR.glob("sogudiff_*.pt"))


def resolve_checkpoint(checkpoint: Optional[str]) -> Path:
    """The checkpoint file of ``checkpoint``: ``None`` -> the default; a shipped name (``pass``, ``joint``,
    ...: no slash, no ``.pt``) -> ``checkpoints/sogudiff_<name>.pt``; anything else -> a path, relative to the
    working directory or, where it is not there, to the project root (``planners/sogudiff/checkpoints/...``
    as the shipped configs name it, which then works from any directory with the installed package).  A
    missing file raises FileNotFoundError naming the shipped ones."""
    if not checkpoint:
        path = DEFAULT_CHECKPOINT
    else:
        text = str(checkpoint)
        named = "/" not in text and "\\" not in text and not text.endswith(".pt")
        path = CHECKPOINT_DIR / f"sogudiff_{text}.pt" if named else Path(text)
        if not named and not path.exists() and not path.is_absolute():
            in_project = CHECKPOINT_DIR.parents[2] / path
            path = in_project if in_project.exists() else path
    if not path.exists():
        raise FileNotFoundError(
            f"SoGuDiff checkpoint not found: {path}. Shipped checkpoints (planner.checkpoint=<name>): "
            f"{shipped_checkpoints()}; or train one with `python -m planners.sogudiff.train` and pass "
            f"planner.checkpoint=<path>.")
    return path


def observation_conditioning(observations: Sequence[Observation]) -> dict:
    """The sampler's batched ego-frame conditioning for observations (step 1 of the module docstring):
    start token (v0, omega0), goal, the 10 nearest pedestrians with their mask, the local map."""
    return {
        "start": np.array([[o.robot[3], o.robot[4]] for o in observations], dtype=np.float32),
        "goal": np.array([o.ego_goal() for o in observations], dtype=np.float32),
        "obstacles": np.array([o.ego_pedestrians() for o in observations], dtype=np.float32),
        "obstacle_mask": np.array([o.pedestrian_mask for o in observations], dtype=bool),
        "map": np.array([o.local_map for o in observations], dtype=np.float32),
        "has_map": np.array([o.has_map for o in observations], dtype=bool),
    }


def _to_world(obs: Observation, xy_ego: np.ndarray) -> np.ndarray:
    c, s = math.cos(obs.heading), math.sin(obs.heading)
    return obs.position + np.asarray(xy_ego) @ np.array([[c, s], [-s, c]])


def _reported(info: dict) -> dict:
    """The step diagnostics handed to the benchmark: the float entries and the ``fault`` message, if any."""
    out = {k: v for k, v in info.items() if isinstance(v, float)}
    if info.get("fault"):
        out["fault"] = str(info["fault"])
    return out


class SoGuDiffPlanner(Planner):
    """The SoGuDiff planner; see the module docstring."""

    metadata = PlannerMetadata(name="sogudiff", kinematics="unicycle", stochastic=True)
    supports_batch = True
    supports_refill = True

    def __init__(self, checkpoint: Optional[str] = None, style=(0.0, 0.0, 0.0, 0.0), style_weight=5.0,
                 scene_weight: float = 1.0, guidance_mode: str = "per_axis", normalize_weights: bool = True,
                 num_samples: int = 5, ddim_steps: int = 20, use_projection: bool = True, threads: int = 2,
                 backend: str = "fused", seed: int = 0, projection: Optional[dict] = None,
                 retry_candidates: int = 0, evasive_stop: bool = False, escape_headings: int = 0,
                 solver: str = "ddim", timestep_spacing: str = "leading", goal_neutral_radius: float = 0.0,
                 style_gate: bool = False, scene_threads: int = 1):
        from planners.sogudiff.projection.ocp import FeasibilityProjection, ProjectionConfig
        from planners.sogudiff.runtime.sampler import GuidedSampler

        self.style = validate_style(style, name="style")
        self._check_guidance(style_weight, scene_weight, guidance_mode, num_samples, ddim_steps)
        if int(retry_candidates) < 0 or int(retry_candidates) != retry_candidates:
            raise ValueError(f"retry_candidates = {retry_candidates!r}; allowed: an integer >= 0 (0 = the paper's "
                             f"controlled stop at the first rejected projection)")
        self.retry_candidates = int(retry_candidates)
        self.evasive_stop = bool(evasive_stop)
        if isinstance(escape_headings, bool) or int(escape_headings) != escape_headings or escape_headings < 0:
            raise ValueError(f"escape_headings = {escape_headings!r}; allowed: an integer >= 0 (0 = no escape "
                             f"fallback, the paper's controlled stop)")
        self.escape_headings = int(escape_headings)
        if isinstance(goal_neutral_radius, bool) or not (math.isfinite(float(goal_neutral_radius))
                                                         and float(goal_neutral_radius) >= 0):
            raise ValueError(f"goal_neutral_radius = {goal_neutral_radius!r}; allowed: a finite distance >= 0 in "
                             f"metres (0 = the paper: the style applies up to the goal)")
        self.goal_neutral_radius = float(goal_neutral_radius)
        if not isinstance(style_gate, (bool, np.bool_)):
            raise ValueError(f"style_gate = {style_gate!r}; allowed: true (prox, pass and group at 0 where no "
                             f"pedestrian is near enough for them to matter) or false (the paper)")
        self.style_gate = bool(style_gate)
        path = resolve_checkpoint(checkpoint)
        self.checkpoint = path
        self.fingerprint = file_fingerprint(path)
        self.use_projection = bool(use_projection)
        self.base_seed = int(seed)
        self._sampler_kwargs = dict(num_samples=int(num_samples), ddim_steps=int(ddim_steps), mode=guidance_mode,
                                    style_weight=style_weight, scene_weight=float(scene_weight),
                                    normalize_weights=bool(normalize_weights), threads=int(threads),
                                    backend=backend, solver=solver, timestep_spacing=timestep_spacing,
                                    scene_threads=scene_threads)
        self.sampler = GuidedSampler(str(path), **self._sampler_kwargs)
        self.projection = FeasibilityProjection(ProjectionConfig(**(projection or {})))
        self._episodes: dict[Any, _EpisodeState] = {}
        self._last_id: Any = None
        self._last_state: Optional[_EpisodeState] = None
        self._info: dict = {}

    # -- configuration ------------------------------------------------------------------------
    @staticmethod
    def _check_guidance(style_weight, scene_weight, mode, num_samples, ddim_steps) -> None:
        weights = np.atleast_1d(np.asarray(style_weight, dtype=float))
        if weights.shape not in ((1,), (4,)) or not np.all(np.isfinite(weights)) or np.any(weights < 0):
            raise ValueError(f"style_weight = {style_weight!r}: one or four finite values >= 0 expected")
        if not (math.isfinite(float(scene_weight)) and float(scene_weight) >= 0):
            raise ValueError(f"scene_weight = {scene_weight!r}: must be finite and >= 0")
        if mode not in GUIDANCE_MODES:
            raise ValueError(f"guidance_mode = {mode!r}; allowed: {list(GUIDANCE_MODES)}")
        if int(num_samples) < 1:
            raise ValueError(f"num_samples = {num_samples!r}; must be >= 1")
        if not 1 <= int(ddim_steps) <= 100:
            raise ValueError(f"ddim_steps = {ddim_steps!r}; allowed range [1, 100]")

    def set_style(self, style) -> None:
        """Change the style vector (four values in [-1, 1]); takes effect at the next step."""
        self.style = validate_style(style, name="style")

    def configure(self, **changes) -> None:
        """Change guidance settings during an episode: style_weight, scene_weight, guidance_mode (as ``mode``),
        normalize_weights, num_samples, ddim_steps, solver, timestep_spacing, scene_threads."""
        kw = dict(self._sampler_kwargs)
        if "guidance_mode" in changes:
            changes["mode"] = changes.pop("guidance_mode")
        unknown = set(changes) - set(kw)
        if unknown:
            raise ValueError(f"configure: unknown key(s) {sorted(unknown)}; allowed {sorted(kw)}")
        kw.update(changes)
        self._check_guidance(kw["style_weight"], kw["scene_weight"], kw["mode"], kw["num_samples"],
                             kw["ddim_steps"])
        from planners.sogudiff.runtime.sampler import GuidedSampler

        self.sampler = GuidedSampler(str(self.checkpoint), **kw)
        self._sampler_kwargs = kw

    # -- episodes -----------------------------------------------------------------------------
    def reset(self, scene_info: SceneInfo) -> None:
        self._episodes = {}
        self.reset_batch([scene_info])
        self._last_id = scene_info.episode_id

    def reset_batch(self, scene_infos: Sequence[SceneInfo]) -> None:
        """Start the episodes of ``scene_infos``; episodes already running keep their state (refills)."""
        self._episodes.update({si.episode_id: _EpisodeState(seed=int(si.seed)) for si in scene_infos})
        self._limits = scene_infos[0].limits
        self._dt = scene_infos[0].dt

    def end_episode(self, episode_id) -> None:
        """Forget a finished lockstep episode."""
        self._episodes.pop(episode_id, None)

    def act(self, obs: Observation) -> tuple[float, float]:
        return self.act_batch([obs], [self._last_id])[0]

    def act_batch(self, observations: Sequence[Observation], episode_ids: Sequence[Any]) -> list[tuple[float, float]]:
        B = len(observations)
        t0 = time.perf_counter()
        cond = observation_conditioning(observations)
        style = np.repeat(self.style[None, :].astype(np.float32), B, axis=0)
        if self.goal_neutral_radius > 0:  # neutral within the radius of the goal
            near = [float(np.hypot(*(o.goal - o.position))) < self.goal_neutral_radius for o in observations]
            style[np.asarray(near, dtype=bool)] = 0.0
        if self.style_gate:  # an axis at 0 where it cannot change the expert's plan
            from planners.sogudiff.style_gate import gate_style

            style = gate_style(style, observations, float(self._limits.v_max))
        states = [self._episodes.setdefault(eid, _EpisodeState(seed=self.base_seed)) for eid in episode_ids]
        # each episode's noise comes from its own seed and step: the same sample path in any batch
        seeds = [[self.base_seed, st.seed, st.step] for st in states]
        sample_error = ""
        try:
            candidates = np.asarray(self.sampler.sample(cond, style, seed=seeds), dtype=np.float64)  # [B,N,32,2]
        except Exception as exc:  # never raise out of act: controlled stop below
            candidates, sample_error = None, f"{type(exc).__name__}: {exc}"
        t_sample = (time.perf_counter() - t0) / B

        actions = [self._finish_step(b, obs, st, candidates, sample_error, t_sample)
                   for b, (obs, st) in enumerate(zip(observations, states))]
        self._info = _reported(states[-1].info) if states else {}
        if states:
            self._last_id = episode_ids[-1]
            self._last_state = states[-1]
        return actions

    def _finish_step(self, b: int, obs: Observation, st: "_EpisodeState", candidates, sample_error: str,
                     t_sample: float) -> tuple[float, float]:
        """Selector -> projection -> (v, omega) for episode ``b`` of a batch (Sec. IV-B, IV-C); never raises."""
        from planners.sogudiff.projection.escape import choose_escape
        from planners.sogudiff.projection.ocp import (braking_reference, controlled_stop, extract_action,
                                                  nearest_static_cells, projected_command)
        from planners.sogudiff.selector import select

        v_prev, w_prev = float(obs.robot[3]), float(obs.robot[4])
        info = {"sample_ms": 1e3 * t_sample, "select_ms": 0.0, "project_ms": 0.0, "stopped": 0.0,
                "projection_rejected": 0.0, "projection_retries": 0.0, "model_fault": 0.0,
                "evasive_stop": 0.0, "escape": 0.0}
        action = None
        try:
            if candidates is None:
                raise RuntimeError(sample_error or "sampler failed")
            cand = candidates[b]
            finite = np.all(np.isfinite(cand.reshape(cand.shape[0], -1)), axis=1)
            if not finite.any():
                info["model_fault"] = 1.0
                raise RuntimeError("no finite candidate (NaN in the model output)")
            cand = cand[finite]
            peds = obs.ego_pedestrians()[obs.pedestrian_mask]
            cells = nearest_static_cells(obs.local_map) if obs.has_map else np.zeros((0, 2))
            t1 = time.perf_counter()
            idx, reward, safe = select(cand, obs.ego_goal(), peds, cells)
            info["select_ms"] = 1e3 * (time.perf_counter() - t1)
            ref = cand[idx]
            st.candidates_world = np.stack([_to_world(obs, c) for c in cand])
            if self.use_projection:
                t2 = time.perf_counter()
                res = self.projection.solve(ref, v_prev, w_prev, peds, cells)
                for alt in self._retry_order(idx, reward, safe):
                    if res.accepted:
                        break
                    info["projection_retries"] = info.get("projection_retries", 0.0) + 1.0
                    res = self.projection.solve(cand[alt], v_prev, w_prev, peds, cells)
                if not res.accepted and self.evasive_stop:
                    stop = self.projection.solve(braking_reference(v_prev, self.projection.config), v_prev, w_prev,
                                                 peds, cells)
                    if stop.accepted:  # brake along a path that keeps the clearance instead of straight ahead
                        res = stop
                        info["evasive_stop"] = 1.0
                        info["projection_rejected"] = 1.0
                if not res.accepted and self.escape_headings:
                    esc = choose_escape(self.projection, res, v_prev, w_prev, peds, cells, self.escape_headings)
                    if esc is not None:  # leave the obstacles' predicted paths instead of standing in them
                        res = esc
                        info["escape"] = 1.0
                        info["projection_rejected"] = 1.0
                info["project_ms"] = 1e3 * (time.perf_counter() - t2)
                v_cmd, w_cmd, was_stopped = projected_command(res, v_prev, w_prev, dt_env=self._dt)
                action = (v_cmd, w_cmd)
                if was_stopped:
                    info["projection_rejected"] = 1.0
                    info["stopped"] = 1.0
                else:
                    st.plan_world = _to_world(obs, res.states[:, :2])
            else:
                action = extract_action(self._reference_states(ref, v_prev, w_prev), v_prev, w_prev)
                st.plan_world = _to_world(obs, ref)
        except Exception as exc:
            info["fault"] = f"{type(exc).__name__}: {exc}"
            action = None
        if action is None or not all(math.isfinite(a) for a in action):
            action = controlled_stop(v_prev, w_prev)
            info["stopped"] = 1.0
        st.step += 1
        st.info = info
        return float(action[0]), float(action[1])

    def _retry_order(self, chosen: int, reward: np.ndarray, safe: np.ndarray) -> list[int]:
        """The candidates tried after a rejected projection of ``chosen``: the selector's order (safe ones
        first, then by reward), at most ``retry_candidates`` of them (none by default, as in the paper)."""
        if self.retry_candidates == 0:
            return []
        order = sorted(range(len(reward)), key=lambda i: (not bool(safe[i]), -float(reward[i])))
        return [i for i in order if i != chosen][: self.retry_candidates]

    @staticmethod
    def _reference_states(ref: np.ndarray, v0: float, w0: float) -> np.ndarray:
        """Finite-difference unicycle states [32, 5] of a raw candidate (the "no projection" ablation)."""
        ref = np.array(ref, dtype=np.float64)
        ref[0] = 0.0
        d = np.diff(ref, axis=0)
        theta = np.concatenate([[0.0], np.unwrap(np.arctan2(d[:, 1], d[:, 0]))])
        v = np.concatenate([[v0], np.linalg.norm(d, axis=1) / 0.05])
        omega = np.concatenate([[w0], np.diff(theta) / 0.05])
        return np.column_stack([ref, theta, np.clip(v, 0.0, 1.0), np.clip(omega, -math.pi, math.pi)])

    # -- diagnostics ------------------------------------------------------------------------------
    def startup_note(self) -> str:
        """What the first step waits for, shown by the evaluator's progress bar."""
        backend = self._sampler_kwargs["backend"]
        if backend == "bf16":
            return "torch.compile of the bfloat16 sampler (about 20 s per new batch size)"
        if backend == "fused":
            return "loading the fused sampler's numba kernels (compiled once per machine, then cached)"
        return f"building the {backend} sampler"

    def step_info(self) -> dict:
        return dict(self._info)

    def step_info_for(self, episode_id) -> dict:
        st = self._episodes.get(episode_id)
        return {} if st is None else _reported(st.info)

    def last_plan(self) -> Optional[np.ndarray]:
        """The world-frame plan of the last episode stepped (kept after that episode ends)."""
        st = self._last_state
        return None if st is None else st.plan_world

    def last_candidates(self) -> Optional[np.ndarray]:
        st = self._last_state
        return None if st is None else st.candidates_world
