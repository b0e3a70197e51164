"""Run a planner on scenes: the evaluation loop, callable from Python without Hydra.

``run_episodes(planner, scenes, ...)`` drives each scene's episode with
:class:`envs.simulator.CrowdSim` and yields every episode as soon as it ends.
Planners that set ``supports_batch = True`` run up to ``batch_size`` episodes in
lockstep: one ``act_batch`` call per step for all running episodes, so a learned
planner sees one batched forward pass.  A planner that also sets
``supports_refill = True`` gets a new episode started (``reset_batch`` with that
one scene) as soon as one ends, so the batch stays full; otherwise the next batch
starts when the whole batch has ended.  Other planners run one episode at a time.

Seeding: each episode's planner seed is :func:`episode_seed` of the run seed and
the episode's own (suite, index), never of its batch-mates, so a stochastic
planner that draws from it (and its step count) gives an episode the same sample
path alone, in any batch size and with or without refills.

Faults are contained per episode: a planner that raises or returns a non-finite
action ends that episode with ``Outcome.ERROR`` and the traceback in
``EpisodeLog.error``; the run goes on.  (In lockstep mode an exception from
``act_batch`` cannot be attributed to one episode, so every episode still running
is marked as an error.)  Exceptions a planner catches itself and recovers from are
reported through a ``fault`` string in its step info; they are counted per episode
in ``EpisodeLog.faults`` with the first message in ``EpisodeLog.fault_message``.

Example::

    from bench.runner import run_episodes
    from envs.scenarios import iter_scenes
    from baselines.orca_planner import OrcaPlanner
    for log, metrics in run_episodes(OrcaPlanner(), iter_scenes("random_crowd", 0, 10)):
        print(log.index, log.outcome, metrics["ttg"])
"""

from __future__ import annotations

import math
import time
import traceback
import zlib
from dataclasses import dataclass
from typing import Any, Callable, Iterable, Iterator, Optional

import numpy as np

from envs.simulator import CrowdSim, SimConfig
from envs.types import EpisodeLog, Outcome, Scene
from planners.base import SceneInfo


def episode_seed(base_seed: int, scene: Scene) -> int:
    """Per-episode planner seed in [0, 2^31): a fixed function of the run seed and the episode's (suite, index).

    Nothing else enters, so an episode's seed is the same whichever episodes share its batch.
    """
    entropy = [int(base_seed) & 0xFFFFFFFF, zlib.crc32(str(scene.suite).encode("utf-8")), int(scene.index) & 0xFFFFFFFF]
    return int(np.random.SeedSequence(entropy).generate_state(1)[0] & 0x7FFFFFFF)


def _finite_action(action) -> tuple[float, float]:
    v, w = action
    v, w = float(v), float(w)
    if not (math.isfinite(v) and math.isfinite(w)):
        raise ValueError(f"planner returned a non-finite action (v, omega) = ({v!r}, {w!r})")
    return v, w


_NUMERIC = (int, float, bool, np.number)


def _step_info(planner, episode_id=None, fn=None) -> dict:
    """Per-step diagnostics: ``step_info_for(episode_id)`` in lockstep mode when the planner has it, else
    ``step_info()`` (``fn``: that bound method, looked up once per episode by the caller).  Numeric entries
    are kept, and a non-empty ``fault`` string (an exception the planner caught itself)."""
    if fn is None:
        fn = getattr(planner, "step_info_for", None) if episode_id is not None else None
    try:
        if fn is not None:
            info = (fn(episode_id) if episode_id is not None else fn()) or {}
        else:
            fn = getattr(planner, "step_info", None)
            info = (fn() or {}) if fn is not None else {}
    except Exception as exc:  # a broken diagnostics hook is itself a fault, but never ends the episode
        return {"fault": f"step_info raised {type(exc).__name__}: {exc}"}
    out = {k: v for k, v in info.items() if isinstance(v, _NUMERIC)}
    fault = info.get("fault")
    if fault:
        out["fault"] = str(fault)
    return out


@dataclass
class _Episode:
    """One running episode: its simulator, id and fault count."""

    sim: CrowdSim
    episode_id: Any
    faults: int = 0
    fault_message: str = ""

    def step(self, v: float, w: float, latency: float, info: dict) -> None:
        fault = info.pop("fault", None)
        if fault:
            self.faults += 1
            self.fault_message = self.fault_message or fault[-2000:]
        self.sim.step(v, w, latency=latency, info=info)

    def log(self) -> EpisodeLog:
        log = self.sim.log()
        log.faults, log.fault_message = self.faults, self.fault_message
        return log


def _run_single(planner, scene: Scene, config: SimConfig, seed: int) -> EpisodeLog:
    ep = _Episode(CrowdSim(scene, config), (scene.suite, scene.index))
    try:
        planner.reset(SceneInfo.from_scene(scene, config, seed, episode_id=ep.episode_id))
    except Exception:
        ep.sim.mark_error(traceback.format_exc())
        return ep.log()
    sim = ep.sim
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
        ep.step(v, w, latency, _step_info(planner, fn=info_fn) if info_fn is not None else {})
        obs = sim.observation()
    return ep.log()


def _run_lockstep(planner, scenes: Iterator[Scene], config: SimConfig, base_seed: int, batch_size: int,
                  on_step: Optional[Callable[[int], None]]) -> Iterator[EpisodeLog]:
    """Lockstep episodes, each yielded when it ends; refilled one by one when the planner supports it."""
    refill = bool(getattr(planner, "supports_refill", False))
    end_episode = getattr(planner, "end_episode", None)
    running: list[_Episode] = []
    started = 0
    exhausted = False

    def finish(ep: _Episode) -> EpisodeLog:
        if end_episode is not None:
            try:
                end_episode(ep.episode_id)
            except Exception:  # releasing state must not lose the finished episode
                pass
        return ep.log()

    while True:
        if not exhausted and (refill or not running):
            new: list[_Episode] = []
            infos = []
            while len(running) + len(new) < batch_size:
                scene = next(scenes, None)
                if scene is None:
                    exhausted = True
                    break
                ep = _Episode(CrowdSim(scene, config), (scene.suite, scene.index, started))
                started += 1
                new.append(ep)
                infos.append(SceneInfo.from_scene(scene, config, episode_seed(base_seed, scene), ep.episode_id))
            if new:
                try:
                    planner.reset_batch(infos)
                    running += new
                except Exception:
                    tb = traceback.format_exc()
                    for ep in new:
                        ep.sim.mark_error(tb)
                        yield finish(ep)
                    continue
        if not running:
            return
        obs = [ep.sim.observation() for ep in running]
        t0 = time.perf_counter()
        try:
            actions = planner.act_batch(obs, [ep.episode_id for ep in running])
            if len(actions) != len(running):
                raise ValueError(f"act_batch returned {len(actions)} actions for {len(running)} observations")
        except Exception:
            tb = traceback.format_exc()
            for ep in running:
                ep.sim.mark_error(tb)
                yield finish(ep)
            running = []
            continue
        latency = (time.perf_counter() - t0) / len(running)
        for ep, action in zip(running, actions):
            info = _step_info(planner, ep.episode_id)
            try:
                v, w = _finite_action(action)
            except Exception:
                ep.sim.mark_error(traceback.format_exc())
                continue
            ep.step(v, w, latency, info)
        if on_step is not None:
            on_step(len(running))
        still = []
        for ep in running:
            if ep.sim.done:
                yield finish(ep)
            else:
                still.append(ep)
        running = still


def run_episodes(planner, scenes: Iterable[Scene], config: SimConfig = SimConfig(), batch_size: int = 32,
                 base_seed: int = 0, metrics_fn: Optional[Callable[[EpisodeLog], dict]] = None,
                 on_step: Optional[Callable[[int], None]] = None) -> Iterator[tuple[EpisodeLog, dict]]:
    """Yield ``(EpisodeLog, metrics)`` for each scene as its episode ends.

    One episode at a time the order is the scenes' order; in lockstep mode episodes
    end in any order (``log.suite`` and ``log.index`` say which scene each is).
    ``metrics_fn`` defaults to :func:`bench.metrics.episode_metrics`.  ``on_step(n)``
    is called after each lockstep step with the number of episodes that stepped
    (a progress signal while a long batch runs).
    """
    if metrics_fn is None:
        from bench.metrics import episode_metrics as metrics_fn
    if isinstance(batch_size, bool) or int(batch_size) != batch_size or int(batch_size) < 1:
        raise ValueError(f"batch_size must be an integer >= 1, got {batch_size!r}")
    lockstep = bool(getattr(planner, "supports_batch", False)) and int(batch_size) > 1
    if lockstep:
        for log in _run_lockstep(planner, iter(scenes), config, base_seed, int(batch_size), on_step):
            yield log, metrics_fn(log)
        return
    for scene in scenes:
        log = _run_single(planner, scene, config, episode_seed(base_seed, scene))
        yield log, metrics_fn(log)


def is_error(log: EpisodeLog) -> bool:
    return log.outcome is Outcome.ERROR
