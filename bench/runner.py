"""Run a planner on scenes: the evaluation loop, callable from Python without Hydra.

``run_episodes(planner, scenes, ...)`` drives each scene's episode with
:class:`envs.simulator.CrowdSim`.  Planners that set ``supports_batch = True``
run ``batch_size`` episodes in lockstep: one ``act_batch`` call per step for all
running episodes, so a learned planner sees one batched forward pass.  Other
planners run one episode at a time.

Faults are contained per episode: a planner that raises or returns a non-finite
action ends that episode with ``Outcome.ERROR`` and the traceback in
``EpisodeLog.error``; the run goes on.  (In lockstep mode an exception from
``act_batch`` cannot be attributed to one episode, so every episode of that batch
still running is marked as an error.)

Example::

    from bench.runner import run_episodes
    from envs.scenarios import iter_scenes
    from baselines.orca_planner import OrcaPlanner
    for log, metrics in run_episodes(OrcaPlanner(), iter_scenes("random_crowd", 0, 10)):
        print(log.outcome, metrics["ttg"])
"""

from __future__ import annotations

import math
import time
import traceback
from typing import Callable, Iterable, Iterator, Optional

import numpy as np

from envs.simulator import CrowdSim, SimConfig
from envs.types import EpisodeLog, Outcome, Scene
from planners.base import SceneInfo


def scene_info(scene: Scene, config: SimConfig, seed: int, episode_id) -> SceneInfo:
    return SceneInfo(goal=scene.goal.copy(), robot_radius=scene.robot_radius, dt=config.dt, limits=config.limits,
                     occupancy=scene.occupancy, ped_goals=scene.ped_goals.copy(), ped_radii=scene.ped_radii.copy(),
                     seed=seed, episode_id=episode_id, category=scene.category,
                     extras={"suite": scene.suite, "index": scene.index})


def episode_seed(base_seed: int, scene: Scene) -> int:
    """Per-episode planner seed: a fixed function of the run seed and the scene index."""
    return int((int(base_seed) * 1_000_003 + int(scene.index) * 7919 + 17) % (2**31 - 1))


def _finite_action(action) -> tuple[float, float]:
    v, w = action
    v, w = float(v), float(w)
    if not (math.isfinite(v) and math.isfinite(w)):
        raise ValueError(f"planner returned a non-finite action (v, omega) = ({v!r}, {w!r})")
    return v, w


_NUMERIC = (int, float, bool, np.number)


def _step_info(planner, episode_id=None, fn=None) -> dict:
    """Numeric per-step diagnostics: ``step_info_for(episode_id)`` in lockstep mode when the planner has it,
    else ``step_info()`` (``fn``: that bound method, looked up once per episode by the caller)."""
    if fn is None:
        fn = getattr(planner, "step_info_for", None) if episode_id is not None else None
    try:
        if fn is not None:
            info = (fn(episode_id) if episode_id is not None else fn()) or {}
        else:
            fn = getattr(planner, "step_info", None)
            info = (fn() or {}) if fn is not None else {}
    except Exception:  # diagnostics must never break a run
        return {}
    return {k: v for k, v in info.items() if isinstance(v, _NUMERIC)}


def _run_single(planner, scene: Scene, config: SimConfig, seed: int) -> EpisodeLog:
    sim = CrowdSim(scene, config)
    try:
        planner.reset(scene_info(scene, config, seed, episode_id=(scene.suite, scene.index)))
    except Exception:
        sim.mark_error(traceback.format_exc())
        return sim.log()
    obs = sim.observation()
    info_fn = getattr(planner, "step_info", None)
    clock = time.perf_counter
    while not sim.done:
        t0 = clock()
        try:
            v, w = _finite_action(planner.act(obs))
        except Exception:
            sim.mark_error(traceback.format_exc())
            break
        latency = clock() - t0
        sim.step(v, w, latency=latency, info=_step_info(planner, fn=info_fn) if info_fn is not None else None)
        obs = sim.observation()
    return sim.log()


def _run_lockstep(planner, scenes: list[Scene], config: SimConfig, seeds: list[int]) -> list[EpisodeLog]:
    sims = [CrowdSim(s, config) for s in scenes]
    ids = [(s.suite, s.index, i) for i, s in enumerate(scenes)]
    try:
        planner.reset_batch([scene_info(s, config, sd, eid) for s, sd, eid in zip(scenes, seeds, ids)])
    except Exception:
        tb = traceback.format_exc()
        for sim in sims:
            sim.mark_error(tb)
        return [sim.log() for sim in sims]
    while True:
        running = [i for i, sim in enumerate(sims) if not sim.done]
        if not running:
            break
        obs = [sims[i].observation() for i in running]
        t0 = time.perf_counter()
        try:
            actions = planner.act_batch(obs, [ids[i] for i in running])
            if len(actions) != len(running):
                raise ValueError(f"act_batch returned {len(actions)} actions for {len(running)} observations")
        except Exception:
            tb = traceback.format_exc()
            for i in running:
                sims[i].mark_error(tb)
            break
        latency = (time.perf_counter() - t0) / len(running)
        for i, action in zip(running, actions):
            info = _step_info(planner, ids[i])
            try:
                v, w = _finite_action(action)
            except Exception:
                sims[i].mark_error(traceback.format_exc())
                continue
            sims[i].step(v, w, latency=latency, info=info)
    return [sim.log() for sim in sims]


def run_episodes(planner, scenes: Iterable[Scene], config: SimConfig = SimConfig(), batch_size: int = 32,
                 base_seed: int = 0, metrics_fn: Optional[Callable[[EpisodeLog], dict]] = None
                 ) -> Iterator[tuple[EpisodeLog, dict]]:
    """Yield ``(EpisodeLog, metrics)`` for each scene, in order, as episodes finish.

    ``metrics_fn`` defaults to :func:`bench.metrics.episode_metrics`.
    """
    if metrics_fn is None:
        from bench.metrics import episode_metrics as metrics_fn
    if int(batch_size) < 1:
        raise ValueError(f"batch_size must be >= 1, got {batch_size!r}")
    lockstep = bool(getattr(planner, "supports_batch", False)) and int(batch_size) > 1
    buffer: list[Scene] = []

    def flush():
        seeds = [episode_seed(base_seed, s) for s in buffer]
        logs = _run_lockstep(planner, buffer, config, seeds) if lockstep else \
            [_run_single(planner, s, config, sd) for s, sd in zip(buffer, seeds)]
        for log in logs:
            yield log, metrics_fn(log)

    for scene in scenes:
        buffer.append(scene)
        if len(buffer) >= (int(batch_size) if lockstep else 1):
            yield from flush()
            buffer = []
    if buffer:
        yield from flush()


def is_error(log: EpisodeLog) -> bool:
    return log.outcome is Outcome.ERROR
