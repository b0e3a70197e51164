"""Train DS-RNN, HEIGHT or NaviSTAR with the recurrent PPO: one command per network, resumable.

    python -m baselines.crowdnav_rl.train rl_network=dsrnn        # conf/train_rl.yaml
    python -m baselines.crowdnav_rl.train rl_network=height total_steps=2000000

1. Warm start (skipped with ``bc.episodes=0``): behaviour cloning from the ORCA robot
   (:mod:`.imitation`; executed with ``bc.noise_std`` noise, labelled without) on training scenes
   and ``bc.dagger_rounds`` DAgger rounds, then the Gaussian's log-std is set to ``init_log_std``.
   With ``init_from=<checkpoint>`` the run starts from that checkpoint's network instead (actor, critic and
   log-std as they are; the same network, size and encoder, checked before any work): a shipped network
   trains on after its ``state.pt`` is gone, best with a new ``train_seed`` so that it meets new scenes.
2. Recurrent PPO (:mod:`.ppo`) on ``num_envs`` training crowds (:mod:`.crowds`: the
   ``random_crowd`` distribution, training seeds from ``train_seed``, the DS-RNN reward, holonomic
   actions tracked by the unicycle), ``rollout_steps`` per update.  The first
   ``critic_warmup_updates`` updates fit the critic alone (the cloned actor is left as it is until its
   advantages mean something).
3. Every ``val_every`` steps the deterministic policy runs ``val_episodes`` held-out scenes (seeds
   ``val_seed + k``, disjoint from the training seeds and from the comparison set's 1010-1509);
   the network with the best success rate (then the fewest collisions) is written to ``best.pt``.
   A resume with another ``val_episodes`` first scores the kept ``best.pt`` on the new set, so that the
   networks it is compared with later were measured on the same scenes; a resume with another ``lr``
   continues with that learning rate (``train.csv`` logs it).

Outputs in ``out_dir``: ``train.csv`` (one row per update), ``val.csv`` and ``val_curve.png``,
``bc.csv``, ``best.pt`` (the shipped format), ``state.pt`` (everything needed to resume; written after every
validation, every ``checkpoint_minutes`` and at the end).  Rerunning the same command resumes from ``state.pt``
and drops the log rows written after it.
"""

from __future__ import annotations

import collections
import math
import shutil
import sys
import time
from pathlib import Path

import numpy as np
import torch
from omegaconf import DictConfig, OmegaConf

from baselines.crowdnav_rl.crowds import TrainingCrowds, dsrnn_reward, training_scene
from baselines.crowdnav_rl.evaluation import validate
from baselines.crowdnav_rl.features import ObservationEncoder
from baselines.crowdnav_rl.imitation import behaviour_cloning, collect_dagger, collect_orca_demos
from baselines.crowdnav_rl.logs import ScalarLogger, append_row, drop_rows_after, plot_validation
from baselines.crowdnav_rl.networks import NETWORKS, build_network, parameter_count
from baselines.crowdnav_rl.policy import RecurrentPolicy, checkpoint_dict, encoder_dict, load_policy, to_tensors
from baselines.crowdnav_rl.ppo import PPOConfig, Rollout, ppo_update
from envs.simulator import SimConfig
from envs.types import Outcome
from planners.apps import print_summary, run_app

#: Columns of ``bc.csv`` (demonstrations, DAgger rounds and cloning epochs fill different ones).
BC_COLUMNS = ("stage", "epoch", "bc_loss", "expert_sr", "expert_cr", "policy_sr", "policy_cr", "demos", "seconds")
#: Config keys that may change between a run and its resume.
RESUMABLE_KEYS = ("total_steps", "checkpoint_minutes", "export_to", "threads", "out_dir", "val_episodes", "lr")


def validate_config(cfg: DictConfig) -> None:
    """Bad keys fail before any episode runs, naming the key and what is allowed."""
    if cfg.rl_network.name not in NETWORKS:
        raise ValueError(f"rl_network.name = {cfg.rl_network.name!r}; allowed: {list(NETWORKS)}")
    for key in ("num_envs", "rollout_steps", "val_every", "ppo.epochs", "ppo.minibatches", "threads"):
        if int(OmegaConf.select(cfg, key)) < 1:
            raise ValueError(f"{key} = {OmegaConf.select(cfg, key)!r}; allowed: an integer >= 1")
    for key in ("bc.episodes", "bc.epochs", "val_episodes", "critic_warmup_updates", "total_steps"):
        if int(OmegaConf.select(cfg, key)) < 0:
            raise ValueError(f"{key} = {OmegaConf.select(cfg, key)!r}; allowed: an integer >= 0")
    if int(cfg.ppo.minibatches) > int(cfg.num_envs):
        raise ValueError(f"ppo.minibatches = {cfg.ppo.minibatches}; allowed: at most num_envs = {cfg.num_envs}")
    if not float(cfg.lr) > 0:
        raise ValueError(f"lr = {cfg.lr!r}; allowed: a positive number")
    if cfg.init_from is not None and not Path(str(cfg.init_from)).is_file():
        raise ValueError(f"init_from = {cfg.init_from!r} is not a file; allowed: null or a checkpoint written by "
                         "this training (best.pt or a shipped network)")


def read_init(cfg: DictConfig, kwargs: dict, encoder: ObservationEncoder) -> dict | None:
    """The ``init_from`` checkpoint, refused unless it holds this run's network, size and encoder."""
    if cfg.init_from is None:
        return None
    _, ckpt = load_policy(Path(str(cfg.init_from)))
    ours = {"network": str(cfg.rl_network.name), "kwargs": kwargs, "encoder": encoder_dict(encoder)}
    for key, need in ours.items():
        if ckpt[key] != need:
            raise ValueError(f"init_from = {cfg.init_from!r} holds {key} {ckpt[key]!r}; this run needs {need!r}")
    return ckpt


def rank(row: dict) -> tuple:
    """Best-network order: success rate, then fewer collisions, then the return."""
    return (round(float(row["val_sr"]), 6), -round(float(row["val_cr"]), 6), float(row["val_return"]))


class Trainer:
    def __init__(self, cfg: DictConfig):
        validate_config(cfg)
        self.cfg = cfg
        self.out = Path(str(cfg.out_dir))
        torch.set_num_threads(int(cfg.threads))
        torch.manual_seed(int(cfg.seed))
        self.rng = np.random.default_rng(int(cfg.seed))
        self.sim_config = SimConfig(dt=float(cfg.env.dt), time_limit=float(cfg.env.time_limit))
        self.reward = dsrnn_reward()
        self.name = str(cfg.rl_network.name)
        self.kwargs = OmegaConf.to_container(cfg.rl_network.kwargs, resolve=True)
        self.net = build_network(self.name, **self.kwargs)
        self.encoder = ObservationEncoder(self.net.input_kind, slots=int(cfg.slots), dt=self.sim_config.dt,
                                          v_pref=float(cfg.v_pref), lidar_beams=int(cfg.rl_network.lidar_beams),
                                          goal_frame=bool(cfg.goal_frame))
        self.init = read_init(cfg, self.kwargs, self.encoder)
        self.out.mkdir(parents=True, exist_ok=True)
        self.ppo = PPOConfig(**OmegaConf.to_container(cfg.ppo, resolve=True))
        self.opt = torch.optim.Adam(self.net.parameters(), lr=float(cfg.lr), eps=1e-5)
        self.critic_opt = torch.optim.Adam(self.net.critic_parameters(), lr=float(cfg.lr), eps=1e-5)
        self.scalars = ScalarLogger(self.out / "tensorboard")
        self.step = 0
        self.updates = 0
        self.episodes = 0
        self.next_val = 0
        self.best: dict = {}
        self.seconds = 0.0
        self.recent = collections.deque(maxlen=200)

    # -- logging and checkpoints ---------------------------------------------------------------
    def log(self, file: str, row: dict) -> None:
        append_row(self.out / file, row, BC_COLUMNS if file == "bc.csv" else None)
        print(f"[train_rl {self.name}] " + " ".join(f"{k}={v:.4g}" if isinstance(v, float) else f"{k}={v}"
                                                    for k, v in row.items()), file=sys.stderr, flush=True)

    def comparable_config(self) -> dict:
        return {k: v for k, v in OmegaConf.to_container(self.cfg, resolve=True).items() if k not in RESUMABLE_KEYS}

    def save_state(self) -> None:
        tmp = self.out / "state.pt.tmp"
        torch.save({"net": self.net.state_dict(), "opt": self.opt.state_dict(),
                    "critic_opt": self.critic_opt.state_dict(), "step": self.step, "updates": self.updates,
                    "episodes": self.episodes, "next_val": self.next_val, "best": self.best,
                    "seconds": self.seconds, "recent": list(self.recent), "rng": self.rng.bit_generator.state,
                    "torch_rng": torch.get_rng_state(), "config": self.comparable_config()}, tmp)
        tmp.replace(self.out / "state.pt")

    def load_state(self) -> bool:
        path = self.out / "state.pt"
        if not path.exists():
            return False
        st = torch.load(path, map_location="cpu", weights_only=False)
        stored = {k: v for k, v in st["config"].items() if k not in RESUMABLE_KEYS}  # a key may turn resumable
        if stored != self.comparable_config():
            raise ValueError(f"{path} was written by another config; use a new out_dir or delete it")
        self.net.load_state_dict(st["net"])
        self.opt.load_state_dict(st["opt"])
        self.critic_opt.load_state_dict(st["critic_opt"])
        for opt in (self.opt, self.critic_opt):  # a resume may continue with another learning rate
            for group in opt.param_groups:
                group["lr"] = float(self.cfg.lr)
        self.step, self.updates, self.episodes = int(st["step"]), int(st["updates"]), int(st["episodes"])
        self.next_val, self.best, self.seconds = int(st["next_val"]), st["best"], float(st["seconds"])
        self.recent.extend(st["recent"])
        self.rng.bit_generator.state = st["rng"]
        torch.set_rng_state(st["torch_rng"])
        for file in ("train.csv", "val.csv"):  # rows logged after the state was saved are computed again
            drop_rows_after(self.out / file, self.step)
        print(f"[train_rl {self.name}] resuming {path} at step {self.step}", file=sys.stderr, flush=True)
        if self.best and self.best.get("val_episodes") != int(self.cfg.val_episodes):
            self.rescore_best()
        return True

    def validation_scenes(self) -> list:
        return [training_scene(int(self.cfg.val_seed) + k) for k in range(int(self.cfg.val_episodes))]

    def rescore_best(self) -> None:
        """Score the kept ``best.pt`` on the current validation set: its row and the file's metadata are
        replaced, and ``val.csv`` gets the new score as a ``rescored`` row beside the one it had when it was
        validated."""
        path = self.out / "best.pt"
        policy, ckpt = load_policy(path)
        old = self.best
        row = {"step": old["step"], **validate(policy, self.validation_scenes(), self.sim_config, self.reward,
                                               self.ppo.gamma),
               "val_episodes": int(self.cfg.val_episodes), "best": 1, "seconds": old.get("seconds", float("nan"))}
        self.best = row
        torch.save({**ckpt, "stats": {**ckpt["stats"], **row}}, path)
        append_row(self.out / "val.csv", {**row, "rescored": 1})
        self.save_state()
        print(f"[train_rl {self.name}] best.pt (step {old['step']}) rescored on {row['val_episodes']} validation "
              f"scenes: val_sr={row['val_sr']:.4g} val_cr={row['val_cr']:.4g} (was {old['val_sr']:.4g} / "
              f"{old['val_cr']:.4g} on {old.get('val_episodes', 'an earlier set of')} scenes)",
              file=sys.stderr, flush=True)

    def policy(self) -> RecurrentPolicy:
        """The training network with a fresh encoder: an encoder holds per-episode slot state, which
        validation must not share with the training crowds."""
        return RecurrentPolicy(self.net, ObservationEncoder(**encoder_dict(self.encoder)))

    def run_validation(self) -> dict:
        self.net.eval()
        row = {"step": self.step, **validate(self.policy(), self.validation_scenes(), self.sim_config, self.reward,
                                            self.ppo.gamma), "val_episodes": int(self.cfg.val_episodes)}
        self.net.train()
        improved = not self.best or rank(row) > rank(self.best)
        row["best"] = int(improved)
        row["seconds"] = self.seconds
        self.log("val.csv", row)
        self.scalars.record(row, self.step, "val")
        if improved:
            self.best = row
            torch.save(checkpoint_dict(self.name, self.kwargs, self.net, self.encoder,
                                       {**row, "parameters": parameter_count(self.net)}), self.out / "best.pt")
        plot_validation(self.out / "val.csv", self.out / "val_curve.png", f"{self.name} validation")
        self.next_val = self.step + int(self.cfg.val_every)
        return row

    # -- stages -------------------------------------------------------------------------------
    def warm_start(self) -> None:
        if self.init is not None:
            self.net.load_state_dict(self.init["state_dict"])
            stats = self.init["stats"]
            print(f"[train_rl {self.name}] starting from {self.cfg.init_from} (its step {stats.get('step')}, "
                  f"val_sr {stats.get('val_sr')})", file=sys.stderr, flush=True)
            return
        bc = self.cfg.bc
        if int(bc.episodes) > 0:
            t0 = time.perf_counter()
            demos, rates = collect_orca_demos(int(bc.episodes), int(self.cfg.train_seed) + int(bc.seed_offset),
                                              self.encoder, self.sim_config, float(bc.safety_inflation),
                                              float(bc.noise_std), int(self.cfg.seed))
            self.log("bc.csv", {"stage": "demos", **rates, "seconds": time.perf_counter() - t0})
            behaviour_cloning(self.net, demos, int(bc.epochs), int(bc.batch_episodes), float(bc.lr),
                              int(self.cfg.seed), log=lambda r: self.log("bc.csv", r))
            for rnd in range(int(bc.dagger_rounds)):
                first = (int(self.cfg.train_seed) + int(bc.seed_offset) + int(bc.episodes)
                         + rnd * int(bc.dagger_episodes))
                self.net.eval()
                more, rates = collect_dagger(self.policy(), int(bc.dagger_episodes), first, self.encoder,
                                             self.sim_config, float(bc.safety_inflation))
                self.net.train()
                demos += more
                self.log("bc.csv", {"stage": f"dagger{rnd + 1}", **rates, "seconds": time.perf_counter() - t0})
                behaviour_cloning(self.net, demos, int(bc.dagger_epochs), int(bc.batch_episodes), float(bc.lr),
                                  int(self.cfg.seed) + rnd + 1, log=lambda r: self.log("bc.csv", r))
            self.seconds += time.perf_counter() - t0
        if not self.net.discrete and self.cfg.init_log_std is not None:
            with torch.no_grad():
                self.net.log_std.fill_(float(self.cfg.init_log_std))

    def collect(self, crowds: TrainingCrowds, carry: dict) -> Rollout:
        """One rollout of ``rollout_steps``; ``carry`` holds the next inputs, state and episode starts."""
        T, B = int(self.cfg.rollout_steps), crowds.num_envs
        keys = list(range(B))
        initial_state = carry["state"]
        store = collections.defaultdict(list)
        state, starts, inputs = carry["state"], carry["starts"], carry["inputs"]
        for _ in range(T):
            with torch.no_grad():
                feats, value, state = self.net.step(inputs, state, starts)
                dist = self.net.distribution(feats)
                action = dist.sample()
                log_prob, _ = self.net.log_prob_entropy(feats, action)
            rewards, dones, finished = crowds.step(action.numpy())
            for ep in finished:
                self.encoder.begin(ep.env)
                self.recent.append((ep.outcome.value, ep.steps, ep.episode_return))
                self.episodes += 1
            for k, v in inputs.items():
                store["in_" + k].append(v)
            store["actions"].append(action)
            store["log_probs"].append(log_prob)
            store["values"].append(value)
            store["rewards"].append(torch.as_tensor(rewards, dtype=torch.float32))
            store["dones"].append(torch.as_tensor(dones, dtype=torch.float32))
            store["starts"].append(starts)
            starts = torch.as_tensor(dones, dtype=torch.float32)
            inputs = to_tensors(self.encoder.encode(crowds.observations(), keys))
        with torch.no_grad():
            _, last_value, _ = self.net.step(inputs, state, starts)
        carry.update(state=state, starts=starts, inputs=inputs)
        self.step += T * B
        return Rollout(inputs={k[3:]: torch.stack(v) for k, v in store.items() if k.startswith("in_")},
                       actions=torch.stack(store["actions"]), log_probs=torch.stack(store["log_probs"]),
                       values=torch.stack(store["values"]), rewards=torch.stack(store["rewards"]),
                       dones=torch.stack(store["dones"]), episode_start=torch.stack(store["starts"]),
                       last_value=last_value, initial_state=initial_state)

    def training_row(self, stats: dict, t_roll: float, t_upd: float, warmup: bool) -> dict:
        rec = list(self.recent)
        n = max(1, len(rec))
        return {"step": self.step, "update": self.updates, "episodes": self.episodes,
                "stage": "critic_warmup" if warmup else "ppo",
                "train_sr": sum(o == Outcome.SUCCESS.value for o, _, _ in rec) / n,
                "train_cr": sum(o in (Outcome.COLLISION.value, Outcome.COLLISION_MAP.value) for o, _, _ in rec) / n,
                "train_return": float(np.mean([r for _, _, r in rec])) if rec else float("nan"),
                **stats, "std": self.net.log_std.exp().mean().item() if not self.net.discrete else float("nan"),
                "lr": self.opt.param_groups[0]["lr"], "rollout_s": t_roll, "update_s": t_upd, "seconds": self.seconds}

    def run(self) -> dict:
        if not self.load_state():
            self.warm_start()
            self.run_validation()
            self.save_state()
        B = int(self.cfg.num_envs)
        crowds = TrainingCrowds(B, int(self.cfg.train_seed) + self.episodes + B * self.updates, self.reward,
                                self.sim_config, float(self.cfg.v_pref))
        for k in range(B):
            self.encoder.begin(k)
        carry = {"state": self.net.initial_state(B), "starts": torch.ones(B),
                 "inputs": to_tensors(self.encoder.encode(crowds.observations(), list(range(B))))}
        last_save = time.perf_counter()
        while self.step < int(self.cfg.total_steps):
            t0 = time.perf_counter()
            rollout = self.collect(crowds, carry)
            t1 = time.perf_counter()
            warmup = self.updates < int(self.cfg.critic_warmup_updates)
            if warmup:
                stats = ppo_update(self.net, self.critic_opt, rollout, self.ppo, self.rng,
                                   params=self.net.critic_parameters(), critic_only=True)
            else:
                stats = ppo_update(self.net, self.opt, rollout, self.ppo, self.rng)
            t2 = time.perf_counter()
            self.updates += 1
            self.seconds += t2 - t0
            row = self.training_row(stats, t1 - t0, t2 - t1, warmup)
            if self.updates % int(self.cfg.log_every) == 0:
                self.log("train.csv", row)
                self.scalars.record(row, self.step, "train")
            if self.step >= self.next_val:  # the state is saved with every validation, so best.pt and it agree
                self.run_validation()
                self.save_state()
                last_save = time.perf_counter()
            if time.perf_counter() - last_save > 60.0 * float(self.cfg.checkpoint_minutes):
                self.save_state()
                last_save = time.perf_counter()
        self.save_state()
        if self.cfg.export_to:
            dst = Path(str(self.cfg.export_to))
            dst.parent.mkdir(parents=True, exist_ok=True)
            shutil.copyfile(self.out / "best.pt", dst)
        best = {("best_step" if k == "step" else k): v for k, v in self.best.items()
                if isinstance(v, (int, float)) and not (isinstance(v, float) and math.isnan(v))}
        return {**best, "step": self.step}


def train(cfg: DictConfig) -> dict:
    """Train from a composed config (the Hydra app's body; callable from Python and tests)."""
    return Trainer(cfg).run()


def app(cfg: DictConfig) -> None:
    print_summary("train_rl", "best", train(cfg))


def main():
    run_app(app, "train_rl")


if __name__ == "__main__":
    main()
