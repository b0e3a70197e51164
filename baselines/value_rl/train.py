"""Train CADRL, LSTM-RL, SARL or RGL: imitation of the ORCA robot, then deep V-learning.

    python -m baselines.value_rl.train model=sarl            # conf/train_value.yaml (Adam, as shipped)
    python -m baselines.value_rl.train model=cadrl export_to=baselines/value_rl/checkpoints/cadrl.pt
    python -m baselines.value_rl.train model=sarl optimizer=sgd il.lr=0.01   # CrowdNav's optimiser

Scenes: the ``random_crowd`` distribution (1-10 pedestrians in a 15 m square,
:func:`envs.scenarios.random_crowd.scene_from_seed`) with training seeds
``train_seed + k`` and validation seeds ``val_seed + k``, both disjoint from the
comparison set's 1010-1509.  Pedestrians ignore the robot, as in the benchmark.

1. Imitation learning: ``il.episodes`` episodes of the ORCA robot
   (:class:`baselines.orca_planner.OrcaPlanner`, 0.15 m safety inflation: CrowdNav's
   invisible-robot demonstrations); timeouts are dropped; each state's target is its
   discounted return ``sum_t gamma_bar^(t-i) r_t`` (:func:`.state.discounted_returns`); MSE,
   Adam (RGL's choice; ``optimizer=sgd``: CrowdNav's SGD with momentum 0.9).
2. Deep V-learning: per episode, run the epsilon-greedy lookahead policy (epsilon decays
   linearly from ``epsilon_start`` to ``epsilon_end`` over ``epsilon_decay`` episodes), push
   each state with the target ``r_t + gamma_bar V_target(s_{t+1})`` (``r_t`` alone at a
   collision or the goal; bootstrapped at a timeout), then ``train_batches`` SGD steps on
   mini-batches from a replay memory of ``capacity`` transitions; the target network is
   copied every ``target_update`` episodes.
3. Every ``val_every`` episodes the greedy policy runs the validation scenes; the network
   with the best mean discounted return is kept (RGL's rule) and written as ``best.pt``
   (and to ``export_to`` when set).  ``state.pt`` + ``replay.npz`` are written every
   ``save_every`` episodes, and a rerun with the same config resumes from them.
"""

from __future__ import annotations

import copy
import csv
import math
import sys
import time
from pathlib import Path

import numpy as np
import torch
from omegaconf import DictConfig, OmegaConf

from planners.apps import print_summary, run_app
from baselines.value_rl.networks import MODELS, build_value_network
from baselines.value_rl.planner import ValuePolicy
from baselines.value_rl.state import discounted_returns
from envs.crowd_env import RewardConfig
from envs.simulator import CrowdSim, SimConfig
from envs.types import Outcome

POLICY_KEYS = ("gamma", "v_pref", "speed_samples", "rotation_samples", "max_rotation", "slots")
#: Columns of ``log.csv`` (imitation rows fill the first group, validation rows the second).
LOG_COLUMNS = ("stage", "epoch", "loss", "states", "demos", "episode", "val_sr", "val_cr", "val_ttg", "val_return",
               "seconds")


def training_scene(seed: int):
    from envs.scenarios.random_crowd import scene_from_seed

    return scene_from_seed(seed, index=seed, suite="random_crowd_train")


class ReplayMemory:
    """A ring buffer of (self_state, pairs, mask, target)."""

    def __init__(self, capacity: int, slots: int):
        from baselines.value_rl.state import PAIR_DIM, SELF_DIM

        self.capacity = int(capacity)
        self.self_state = np.zeros((self.capacity, SELF_DIM), np.float32)
        self.pairs = np.zeros((self.capacity, slots, PAIR_DIM), np.float32)
        self.mask = np.zeros((self.capacity, slots), bool)
        self.target = np.zeros(self.capacity, np.float32)
        self.size = 0
        self.head = 0

    def push(self, s: np.ndarray, p: np.ndarray, m: np.ndarray, t: np.ndarray) -> None:
        for i in range(s.shape[0]):
            k = self.head
            self.self_state[k], self.pairs[k], self.mask[k], self.target[k] = s[i], p[i], m[i], t[i]
            self.head = (self.head + 1) % self.capacity
            self.size = min(self.size + 1, self.capacity)

    def sample(self, rng: np.random.Generator, batch: int):
        idx = rng.integers(0, self.size, batch)
        return (torch.from_numpy(self.self_state[idx]), torch.from_numpy(self.pairs[idx]),
                torch.from_numpy(self.mask[idx]), torch.from_numpy(self.target[idx]))

    def save(self, path: Path) -> None:
        np.savez(path, self_state=self.self_state[:self.size], pairs=self.pairs[:self.size],
                 mask=self.mask[:self.size], target=self.target[:self.size], head=self.head)

    def load(self, path: Path) -> None:
        d = np.load(path)
        n = d["target"].shape[0]
        self.self_state[:n], self.pairs[:n], self.mask[:n], self.target[:n] = (d["self_state"], d["pairs"],
                                                                               d["mask"], d["target"])
        self.size, self.head = n, int(d["head"])


def validate_config(cfg: DictConfig) -> None:
    """Bad keys fail before any episode runs, naming the key and what is allowed."""
    if cfg.model not in MODELS:
        raise ValueError(f"model = {cfg.model!r}; allowed: {list(MODELS)}")
    for key in ("il.episodes", "il.epochs", "rl.episodes", "rl.train_batches", "val_episodes"):
        if int(OmegaConf.select(cfg, key)) < 0:
            raise ValueError(f"{key} = {OmegaConf.select(cfg, key)!r}; allowed: an integer >= 0")
    for key in ("il.batch_size", "rl.batch_size", "rl.capacity", "rl.target_update", "val_every", "save_every"):
        if int(OmegaConf.select(cfg, key)) < 1:
            raise ValueError(f"{key} = {OmegaConf.select(cfg, key)!r}; allowed: an integer >= 1")
    for key in ("rl.epsilon_start", "rl.epsilon_end"):
        v = float(OmegaConf.select(cfg, key))
        if not 0.0 <= v <= 1.0:
            raise ValueError(f"{key} = {v!r}; allowed: a probability in [0, 1]")
    if str(cfg.get("optimizer", "sgd")) not in ("sgd", "adam"):
        raise ValueError(f"optimizer = {cfg.optimizer!r}; allowed: sgd (CrowdNav), adam (RGL)")
    if not 0.0 < float(cfg.policy.gamma) <= 1.0:
        raise ValueError(f"policy.gamma = {cfg.policy.gamma!r}; allowed: (0, 1]")


class Trainer:
    def __init__(self, cfg: DictConfig):
        validate_config(cfg)
        self.cfg = cfg
        self.out = Path(str(cfg.out_dir))
        self.out.mkdir(parents=True, exist_ok=True)
        torch.manual_seed(int(cfg.seed))
        torch.set_num_threads(int(cfg.threads))
        self.rng = np.random.default_rng(int(cfg.seed))
        self.sim_config = SimConfig(dt=float(cfg.env.dt), time_limit=float(cfg.env.time_limit))
        self.reward = RewardConfig(timeout=None)  # the timeout step is scored like a running step
        self.net = build_value_network(str(cfg.model))
        pol = cfg.policy
        self.policy = ValuePolicy(self.net, gamma=float(pol.gamma), v_pref=float(pol.v_pref), slots=int(pol.slots),
                                  speed_samples=int(pol.speed_samples), rotation_samples=int(pol.rotation_samples),
                                  max_rotation=float(pol.max_rotation), dt=self.sim_config.dt)
        self.target_net = copy.deepcopy(self.net)
        self.target_policy = copy.copy(self.policy)
        self.target_policy.network = self.target_net
        self.memory = ReplayMemory(int(cfg.rl.capacity), int(pol.slots))
        self.log_path = self.out / "log.csv"

    def make_optimizer(self, lr: float) -> torch.optim.Optimizer:
        """CrowdNav's SGD with momentum 0.9, or Adam (RGL's choice)."""
        name = str(self.cfg.get("optimizer", "sgd"))
        if name == "adam":
            return torch.optim.Adam(self.net.parameters(), lr=lr)
        return torch.optim.SGD(self.net.parameters(), lr=lr, momentum=0.9)

    # -- checkpoints -------------------------------------------------------------------------
    def checkpoint_dict(self, net: torch.nn.Module, extra: dict) -> dict:
        config = {k: OmegaConf.to_container(self.cfg.policy)[k] for k in POLICY_KEYS}
        config.update(dt=self.sim_config.dt, seed=int(self.cfg.seed), il_episodes=int(self.cfg.il.episodes),
                      rl_episodes=int(self.cfg.rl.episodes))
        return {"model": str(self.cfg.model), "state_dict": net.state_dict(), "config": config, "stats": extra}

    def _log(self, row: dict) -> None:
        new = not self.log_path.exists()
        with open(self.log_path, "a", newline="") as f:
            w = csv.DictWriter(f, fieldnames=LOG_COLUMNS, restval="")
            if new:
                w.writeheader()
            w.writerow(row)
        print("[train_value] " + " ".join(f"{k}={v:.4g}" if isinstance(v, float) else f"{k}={v}"
                                          for k, v in row.items()), file=sys.stderr, flush=True)

    # -- episodes ----------------------------------------------------------------------------
    def run_episode(self, scene, epsilon: float) -> tuple[list, list, Outcome, list]:
        """One episode of the lookahead policy; returns the observations, rewards, outcome and the final one."""
        sim = CrowdSim(scene, self.sim_config)
        obs = sim.observation()
        observations, rewards = [], []
        tol = float(scene.robot_radius)
        while not sim.done:
            a = int(self.policy.select([obs], self.sim_config.limits, [tol], epsilon, self.rng)[0])
            res = sim.step(*map(float, self.policy.actions[a]))
            observations.append(obs)
            rewards.append(self.reward(res, self.sim_config.dt))
            obs = sim.observation()
        return observations, rewards, sim.outcome, obs

    def validate(self, episode: int) -> dict:
        base = int(self.cfg.val_seed)
        n = int(self.cfg.val_episodes)
        outcomes, returns, times = [], [], []
        for k in range(n):
            obs, rew, outcome, _ = self.run_episode(training_scene(base + k), 0.0)
            outcomes.append(outcome)
            returns.append(float(discounted_returns(np.asarray(rew), self.policy.discount)[0]))
            if outcome is Outcome.SUCCESS:
                times.append(len(rew) * self.sim_config.dt)
        sr = float(np.mean([o is Outcome.SUCCESS for o in outcomes])) if n else float("nan")
        cr = float(np.mean([o.is_collision for o in outcomes])) if n else float("nan")
        return {"episode": episode, "val_sr": sr, "val_cr": cr,
                "val_ttg": float(np.mean(times)) if times else float("nan"),
                "val_return": float(np.mean(returns)) if n else float("nan")}

    # -- stage 1: imitation ------------------------------------------------------------------
    def imitation(self) -> None:
        from baselines.orca_planner import OrcaPlanner
        from planners.base import SceneInfo

        cfg = self.cfg.il
        if int(cfg.episodes) == 0:
            return
        planner = OrcaPlanner(safety_inflation=float(cfg.safety_inflation))
        S, P, M, T = [], [], [], []
        kept = 0
        t0 = time.perf_counter()
        for k in range(int(cfg.episodes)):
            scene = training_scene(int(self.cfg.train_seed) + 10_000_000 + k)
            sim = CrowdSim(scene, self.sim_config)
            planner.reset(SceneInfo.from_scene(scene, self.sim_config, k, k))
            observations, rewards = [], []
            obs = sim.observation()
            while not sim.done:
                res = sim.step(*planner.act(obs))
                observations.append(obs)
                rewards.append(self.reward(res, self.sim_config.dt))
                obs = sim.observation()
            if sim.outcome is Outcome.TIMEOUT:
                continue
            kept += 1
            s, p, m = self.policy.encode(observations)
            S.append(s), P.append(p), M.append(m)
            T.append(discounted_returns(np.asarray(rewards), self.policy.discount).astype(np.float32))
        data = [torch.from_numpy(np.concatenate(x)) for x in (S, P, M, T)]
        n = data[0].shape[0]
        opt = self.make_optimizer(float(cfg.lr))
        g = torch.Generator().manual_seed(int(self.cfg.seed))
        for epoch in range(int(cfg.epochs)):
            perm = torch.randperm(n, generator=g)
            total = 0.0
            for i in range(0, n, int(cfg.batch_size)):
                idx = perm[i:i + int(cfg.batch_size)]
                loss = torch.nn.functional.mse_loss(self.net(data[0][idx], data[1][idx], data[2][idx]), data[3][idx])
                opt.zero_grad()
                loss.backward()
                opt.step()
                total += float(loss.detach()) * idx.shape[0]
            if epoch % 10 == 9 or epoch == int(cfg.epochs) - 1:
                self._log({"stage": "il", "epoch": epoch + 1, "loss": total / n, "states": n, "demos": kept,
                           "seconds": time.perf_counter() - t0})
        self.target_net.load_state_dict(self.net.state_dict())

    # -- stage 2: deep V-learning --------------------------------------------------------------
    def epsilon(self, episode: int) -> float:
        c = self.cfg.rl
        frac = min(1.0, episode / max(1, int(c.epsilon_decay)))
        return float(c.epsilon_start + frac * (c.epsilon_end - c.epsilon_start))

    def push_episode(self, observations: list, rewards: list, outcome: Outcome, final_obs) -> None:
        s, p, m = self.policy.encode(observations + [final_obs])
        v_next = self.target_policy.values(s[1:], p[1:], m[1:])
        r = np.asarray(rewards, dtype=np.float64)
        target = r + self.policy.discount * v_next
        if outcome is not Outcome.TIMEOUT:  # a collision or the goal ends the return; a timeout only truncates it
            target[-1] = r[-1]
        self.memory.push(s[:-1], p[:-1], m[:-1], target.astype(np.float32))

    def save_state(self, episode: int, best: dict) -> None:
        torch.save({"episode": episode, "net": self.net.state_dict(), "target": self.target_net.state_dict(),
                    "opt": self.opt.state_dict(), "best": best, "rng": self.rng.bit_generator.state,
                    "config": OmegaConf.to_container(self.cfg)}, self.out / "state.pt.tmp")
        self.memory.save(self.out / "replay.tmp.npz")
        (self.out / "replay.tmp.npz").replace(self.out / "replay.npz")
        (self.out / "state.pt.tmp").replace(self.out / "state.pt")

    def run(self) -> dict:
        c = self.cfg.rl
        self.opt = self.make_optimizer(float(c.lr))
        start, best = 0, {"val_return": -math.inf}
        state_path = self.out / "state.pt"
        if state_path.exists():
            st = torch.load(state_path, map_location="cpu", weights_only=False)
            saved = {k: v for k, v in st["config"].items() if k not in ("rl", "out_dir", "export_to", "threads")}
            now = {k: v for k, v in OmegaConf.to_container(self.cfg).items() if k in saved}
            if saved != now:
                raise ValueError(f"{state_path} was written by another config; use a new out_dir or delete it")
            self.net.load_state_dict(st["net"])
            self.target_net.load_state_dict(st["target"])
            self.opt.load_state_dict(st["opt"])
            self.rng.bit_generator.state = st["rng"]
            start, best = int(st["episode"]), st["best"]
            self.memory.load(self.out / "replay.npz")
            print(f"[train_value] resuming {state_path} at episode {start}", file=sys.stderr)
        else:
            self.imitation()
            best = self.validate(0)
            torch.save(self.checkpoint_dict(self.net, best), self.out / "best.pt")
            self._log({"stage": "val", **best})
        t0 = time.perf_counter()
        for ep in range(start, int(c.episodes)):
            obs, rew, outcome, final = self.run_episode(training_scene(int(self.cfg.train_seed) + ep), self.epsilon(ep))
            self.push_episode(obs, rew, outcome, final)
            for _ in range(int(c.train_batches)):
                s, p, m, t = self.memory.sample(self.rng, int(c.batch_size))
                loss = torch.nn.functional.mse_loss(self.net(s, p, m), t)
                self.opt.zero_grad()
                loss.backward()
                self.opt.step()
            done = ep + 1
            if done % int(c.target_update) == 0:
                self.target_net.load_state_dict(self.net.state_dict())
            if done % int(self.cfg.val_every) == 0 or done == int(c.episodes):
                row = self.validate(done)
                row["seconds"] = time.perf_counter() - t0
                self._log({"stage": "val", **row})
                if row["val_return"] > best["val_return"]:
                    best = row
                    torch.save(self.checkpoint_dict(self.net, best), self.out / "best.pt")
            if done % int(self.cfg.save_every) == 0 or done == int(c.episodes):
                self.save_state(done, best)
        if self.cfg.export_to:
            dst = Path(str(self.cfg.export_to))
            dst.parent.mkdir(parents=True, exist_ok=True)
            dst.write_bytes((self.out / "best.pt").read_bytes())
            print(f"[train_value] exported {self.out / 'best.pt'} -> {dst}", file=sys.stderr)
        return best


def train(cfg: DictConfig) -> dict:
    """Train from a composed config (the Hydra app's body; callable from Python and tests)."""
    return Trainer(cfg).run()


def app(cfg: DictConfig) -> None:
    """The Hydra task: train, then print the best validation row."""
    print_summary("train_value", "best", train(cfg))


def main():
    run_app(app, "train_value")


if __name__ == "__main__":
    main()
