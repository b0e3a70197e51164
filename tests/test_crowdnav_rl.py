"""DS-RNN / HEIGHT / NaviSTAR and their recurrent PPO: slots, masks, GAE, clipped objective, mini-batches,
training, resume and the planner."""

from __future__ import annotations

import math

import numpy as np
import pytest
import torch

from baselines.crowdnav_rl.crowds import clip_speed, dsrnn_reward
from baselines.crowdnav_rl.features import ObservationEncoder
from baselines.crowdnav_rl.networks import build_network
from baselines.crowdnav_rl.ppo import clipped_surrogate, clipped_value_loss, gae, recurrent_minibatches
from baselines.crowdnav_rl.tracking import SlotState, assign_slots, to_slots
from envs.scenarios import get_scene
from envs.simulator import CrowdSim, SimConfig

TINY = {"dsrnn": dict(edge_embed=8, edge_hidden=16, attention_dim=8, node_embed=8, node_hidden=16, output_dim=16,
                      mlp_hidden=16),
        "height": dict(embed=16, human_embed=16, heads=2, attention_dim=16, node_hidden=16, mlp_hidden=16),
        "navistar": dict(d=16, ffn=32, heads=2, window=3, actor_hidden=16)}
#: where the padded pedestrians' rows are in each network's inputs (4 real pedestrians)
PADDED = {"dsrnn": ("spatial_edges", slice(4, None)), "height": ("spatial_edges", slice(4, None)),
          "navistar": ("agent_tokens", slice(5, 11))}


def tiny(name: str, **kw):
    torch.manual_seed(0)
    return build_network(name, **TINY[name], **kw)


# -- slots ------------------------------------------------------------------------------------------
def test_slots_follow_each_pedestrian_through_a_simulated_episode():
    sim = CrowdSim(get_scene("random_crowd", 7), SimConfig())
    assert sim.scene.num_pedestrians >= 4
    state = SlotState.empty(10)
    rng = np.random.default_rng(0)
    slot_of_ped = None
    for _ in range(40):
        obs = sim.observation()
        slot_of_row, state = assign_slots(state, obs.pedestrians, obs.pedestrian_mask, 0.25)
        slotted, mask = to_slots(obs.pedestrians, slot_of_row, 10)
        # which simulator pedestrian sits in each slot
        ids = {int(np.argmin(np.linalg.norm(sim.ped_pos - p[:2], axis=1))): k for k, p in enumerate(slotted) if mask[k]}
        if slot_of_ped is None:
            slot_of_ped = ids
        assert ids == slot_of_ped
        if sim.done:
            break
        sim.step(float(rng.uniform(0, 1)), float(rng.uniform(-1, 1)))


def test_slots_survive_a_swap_of_distance_order():
    # two pedestrians crossing: the nearer one becomes the farther one
    state = SlotState.empty(3)
    a = np.array([[1.0, 0.0, 2.5, 0.0], [2.0, 0.0, -2.5, 0.0], [0, 0, 0, 0]])
    m = np.array([True, True, False])
    s0, state = assign_slots(state, a, m, 0.25)
    b = np.array([[1.375, 0.0, -2.5, 0.0], [1.625, 0.0, 2.5, 0.0], [0, 0, 0, 0]])  # rows now the other way round
    s1, state = assign_slots(state, b, m, 0.25)
    assert s1[0] == s0[1] and s1[1] == s0[0] and s1[2] == -1


# -- networks -----------------------------------------------------------------------------------------
def random_inputs(kind: str, B: int, rng: np.random.Generator, n_real: int):
    mask = np.zeros((B, 10), np.float32)
    mask[:, :n_real] = 1.0
    inputs = {"pedestrian_mask": mask, "robot_node": rng.normal(size=(B, 7)).astype(np.float32)}
    if kind == "dsrnn":
        inputs["temporal_edge"] = rng.normal(size=(B, 2)).astype(np.float32)
        inputs["spatial_edges"] = rng.normal(size=(B, 10, 2)).astype(np.float32)
    elif kind == "height":
        inputs["spatial_edges"] = rng.normal(size=(B, 10, 4)).astype(np.float32)
    elif kind == "navistar":
        inputs["agent_tokens"] = rng.normal(size=(B, 12, 4)).astype(np.float32)
        inputs["token_mask"] = np.concatenate([np.ones((B, 1)), mask, np.ones((B, 1))], axis=1).astype(np.float32)
    return inputs


@pytest.mark.parametrize("name", ["dsrnn", "height", "navistar"])
def test_padded_pedestrians_change_nothing(name):
    net = tiny(name)
    rng = np.random.default_rng(1)
    steps = [random_inputs(net.input_kind, 3, rng, n_real=4) for _ in range(5)]
    garbage = []
    for x in steps:
        y = {k: v.copy() for k, v in x.items()}
        key, rows = PADDED[name]
        y[key][:, rows] = rng.normal(scale=50.0, size=y[key][:, rows].shape)
        garbage.append(y)
    outs = []
    for seq in (steps, garbage):
        state = net.initial_state(3)
        feats, vals = [], []
        for x in seq:
            f, v, state = net.step({k: torch.from_numpy(a) for k, a in x.items()}, state)
            feats.append(f)
            vals.append(v)
        outs.append((torch.stack(feats), torch.stack(vals)))
    torch.testing.assert_close(outs[0][0], outs[1][0], rtol=0, atol=1e-6)
    torch.testing.assert_close(outs[0][1], outs[1][1], rtol=0, atol=1e-6)
    # and a real pedestrian does change the output
    other = [{k: v.copy() for k, v in x.items()} for x in steps]
    key, _ = PADDED[name]
    other[0][key][:, 1] += 1.0
    f, _, _ = net.step({k: torch.from_numpy(a) for k, a in other[0].items()}, net.initial_state(3))
    assert not torch.allclose(f, outs[0][0][0])


def test_dsrnn_has_the_original_size():
    from baselines.crowdnav_rl.networks import parameter_count

    assert parameter_count(build_network("dsrnn")) == 957_021


# -- PPO pieces -------------------------------------------------------------------------------------
def test_gae_matches_a_hand_computed_case():
    r = torch.tensor([[1.0], [0.0], [2.0]])
    v = torch.tensor([[0.5], [0.4], [0.3]])
    d = torch.tensor([[0.0], [1.0], [0.0]])
    adv, ret = gae(r, v, d, torch.tensor([0.6]), gamma=0.9, lam=0.8)
    # t=2: 2 + 0.9*0.6 - 0.3; t=1 ends its episode: 0 - 0.4; t=0: (1 + 0.9*0.4 - 0.5) + 0.9*0.8*(-0.4)
    torch.testing.assert_close(adv[:, 0], torch.tensor([0.572, -0.4, 2.24]))
    torch.testing.assert_close(ret[:, 0], torch.tensor([1.072, 0.0, 2.54]))


def test_clipped_surrogate_and_value_loss():
    ratio = torch.tensor([1.5, 0.5, 1.5, 0.5])
    adv = torch.tensor([1.0, 1.0, -1.0, -1.0])
    lp = torch.log(ratio).requires_grad_(True)
    loss = clipped_surrogate(lp, torch.zeros(4), adv, clip=0.2)
    assert loss.item() == pytest.approx(-(1.2 + 0.5 - 1.5 - 0.8) / 4)
    loss.backward()
    # clipped terms carry no gradient, unclipped ones -ratio * A / n
    torch.testing.assert_close(lp.grad, torch.tensor([0.0, -0.125, 0.375, 0.0]))
    v = torch.tensor([1.0, 3.0])
    loss_v = clipped_value_loss(v, torch.tensor([0.0, 2.9]), torch.tensor([1.5, 2.0]), clip=0.2)
    # first: the clipped value 0.2 is farther from 1.5 than 1.0: 1.3^2; second: both 1.0 from the return
    assert float(loss_v) == pytest.approx(0.5 * (1.69 + 1.0) / 2)


def test_recurrent_minibatches_are_whole_environment_columns():
    rng = np.random.default_rng(0)
    parts = recurrent_minibatches(16, 2, rng)
    assert len(parts) == 2 and sorted(np.concatenate(parts).tolist()) == list(range(16))
    with pytest.raises(ValueError, match="num_minibatches"):
        recurrent_minibatches(4, 5, rng)


def test_nothing_crosses_an_episode_boundary_in_a_sequence():
    net = tiny("dsrnn")
    rng = np.random.default_rng(2)
    T, B = 6, 2
    steps = [random_inputs("dsrnn", B, rng, n_real=3) for _ in range(T)]
    inputs = {k: torch.from_numpy(np.stack([s[k] for s in steps])).requires_grad_(k != "pedestrian_mask")
              for k in steps[0]}
    state = tuple(s.normal_().requires_grad_(True) for s in net.initial_state(B))
    starts = torch.zeros(T, B)
    starts[3, 0] = 1.0  # environment 0 starts a new episode at step 3
    feats, values = net.evaluate_sequence(inputs, state, starts)
    (feats[3:, 0].sum() + values[3:, 0].sum()).backward()
    for k in ("robot_node", "temporal_edge", "spatial_edges"):
        assert torch.all(inputs[k].grad[:3, 0] == 0), k  # the earlier episode of env 0
        assert torch.all(inputs[k].grad[:, 1] == 0), k  # the other environment
        assert inputs[k].grad[3:, 0].abs().sum() > 0, k
    assert all(torch.all(s.grad[0] == 0) for s in state)


def test_clip_speed_and_reward():
    np.testing.assert_allclose(clip_speed(np.array([[3.0, 4.0], [0.3, 0.4]]), 1.0), [[0.6, 0.8], [0.3, 0.4]])
    r = dsrnn_reward()
    assert (r.success, r.collision, r.discomfort_dist, r.progress_weight) == (10.0, -20.0, 0.25, 2.0)


def test_encoder_rejects_an_episode_it_did_not_begin():
    enc = ObservationEncoder("dsrnn")
    obs = CrowdSim(get_scene("random_crowd", 0), SimConfig()).observation()
    with pytest.raises(KeyError, match="begin"):
        enc.encode([obs], ["x"])
    enc.begin("x")
    out = enc.encode([obs], ["x"])
    assert out["spatial_edges"].shape == (1, 10, 2) and out["robot_node"].shape == (1, 7)
    assert math.isclose(float(out["pedestrian_mask"].sum()), float(obs.pedestrian_mask.sum()))



def test_goal_frame_gives_the_goal_as_an_offset_from_the_robot():
    obs = CrowdSim(get_scene("random_crowd", 3), SimConfig()).observation()
    absolute, offset = ObservationEncoder("dsrnn"), ObservationEncoder("dsrnn", goal_frame=True)
    for enc in (absolute, offset):
        enc.begin(0)
    a, o = absolute.encode([obs], [0])["robot_node"][0], offset.encode([obs], [0])["robot_node"][0]
    np.testing.assert_allclose(a[3:5], obs.goal, atol=1e-6)
    np.testing.assert_allclose(o[3:5], np.asarray(obs.goal) - np.asarray(obs.robot[:2]), atol=1e-5)
    np.testing.assert_array_equal(np.delete(a, [3, 4]), np.delete(o, [3, 4]))
    absolute, offset = ObservationEncoder("height"), ObservationEncoder("height", goal_frame=True)
    a, o = absolute.encode([obs], [0])["robot_node"][0], offset.encode([obs], [0])["robot_node"][0]
    np.testing.assert_allclose(a[2:4], obs.goal, atol=1e-6)
    np.testing.assert_allclose(o[2:4], np.asarray(obs.goal) - np.asarray(obs.robot[:2]), atol=1e-5)
    np.testing.assert_array_equal(np.delete(a, [2, 3]), np.delete(o, [2, 3]))

# -- training, resume, planner ----------------------------------------------------------------------
def tiny_cfg(tmp_path, name="dsrnn"):
    from hydra import compose, initialize_config_module

    with initialize_config_module(config_module="conf", version_base="1.3"):
        cfg = compose("train_rl", overrides=[f"rl_network={name}", f"out_dir={tmp_path / name}",
                                              "bc.episodes=4", "bc.epochs=1", "bc.dagger_rounds=1",
                                              "bc.dagger_episodes=2", "bc.dagger_epochs=1", "num_envs=2",
                                              "rollout_steps=5", "ppo.epochs=1", "ppo.minibatches=2",
                                              "critic_warmup_updates=1", "val_episodes=2", "val_every=10",
                                              "total_steps=20", "log_every=1"]
                      + [f"rl_network.kwargs.{k}={v}" for k, v in TINY[name].items()])
    return cfg


@pytest.mark.parametrize("name", ["dsrnn", "height", "navistar"])
def test_training_resumes_and_the_planner_loads_its_checkpoint(tmp_path, capsys, name):
    from baselines.crowdnav_rl.planner import RecurrentPPOPlanner
    from baselines.crowdnav_rl.train import train
    from bench.runner import run_episodes

    cfg = tiny_cfg(tmp_path, name)
    out = train(cfg)
    assert out["step"] == 20 and "resuming" not in capsys.readouterr().err
    run = tmp_path / name
    assert {"best.pt", "state.pt", "train.csv", "val.csv", "bc.csv", "val_curve.png"} <= {p.name for p in run.iterdir()}
    import pandas as pd

    log = pd.read_csv(run / "train.csv")
    assert list(log["stage"][:1]) == ["critic_warmup"] and set(log["stage"][1:]) == {"ppo"}
    assert list(pd.read_csv(run / "val.csv")["step"]) == [0, 10, 20]
    bc = pd.read_csv(run / "bc.csv")
    assert list(bc["stage"]) == ["demos", "bc", "dagger1", "bc"] and bc["bc_loss"].notna().sum() == 2
    cfg.total_steps = 30
    out = train(cfg)
    err = capsys.readouterr().err
    assert "resuming" in err and "at step 20" in err and out["step"] == 30
    cfg.ppo.clip = 0.5
    with pytest.raises(ValueError, match="another config"):
        train(cfg)
    cfg.ppo.clip, cfg.lr, cfg.total_steps = 0.2, 3e-5, 40  # a resume may lower the learning rate
    train(cfg)
    assert pd.read_csv(run / "train.csv")["lr"].iloc[-1] == pytest.approx(3e-5)
    assert torch.load(run / "best.pt", weights_only=True)["encoder"]["goal_frame"] is True  # the default
    planner = RecurrentPPOPlanner(network=name, checkpoint=str(run / "best.pt"))
    logs = [lg for lg, _ in run_episodes(planner, [get_scene("random_crowd", i) for i in range(3)], batch_size=2)]
    assert len(logs) == 3 and all(lg.outcome.value in ("success", "timeout", "collision") for lg in logs)
    assert all(lg.clipped_steps == 0 for lg in logs)  # the tracked command is always feasible


def test_planner_is_the_same_alone_and_in_a_batch(tmp_path):
    from baselines.crowdnav_rl.planner import RecurrentPPOPlanner
    from baselines.crowdnav_rl.policy import checkpoint_dict
    from bench.runner import run_episodes

    net = tiny("dsrnn")
    path = tmp_path / "d.pt"
    torch.save(checkpoint_dict("dsrnn", TINY["dsrnn"], net, ObservationEncoder("dsrnn"), {}), path)
    scenes = [get_scene("random_crowd", i) for i in range(3)]
    alone = [lg for s in scenes for lg, _ in run_episodes(RecurrentPPOPlanner(checkpoint=str(path)), [s], batch_size=1)]
    batch = [lg for lg, _ in run_episodes(RecurrentPPOPlanner(checkpoint=str(path)), scenes, batch_size=2)]
    batch.sort(key=lambda lg: lg.index)
    for a, b in zip(alone, batch):
        np.testing.assert_allclose(a.robot_states, b.robot_states, atol=1e-5)
    with pytest.raises(ValueError, match="navistar"):
        RecurrentPPOPlanner(network="navistar", checkpoint=str(path))


def test_goal_frame_reaches_the_checkpoint_and_the_planner(tmp_path):
    from baselines.crowdnav_rl.planner import RecurrentPPOPlanner
    from baselines.crowdnav_rl.train import train

    cfg = tiny_cfg(tmp_path)
    cfg.goal_frame, cfg.total_steps = False, 0  # the originals' absolute goal
    train(cfg)
    path = tmp_path / "dsrnn" / "best.pt"
    assert torch.load(path, weights_only=True)["encoder"]["goal_frame"] is False
    assert RecurrentPPOPlanner(checkpoint=str(path)).policy.encoder.goal_frame is False


def test_training_rejects_bad_keys(tmp_path):
    from baselines.crowdnav_rl.train import train

    cfg = tiny_cfg(tmp_path)
    cfg.ppo.minibatches = 3
    with pytest.raises(ValueError, match="ppo.minibatches"):
        train(cfg)


@pytest.mark.parametrize("name", ["dsrnn", "height", "navistar"])
def test_shipped_checkpoint_runs_two_evaluation_episodes(tmp_path, name):
    import subprocess
    import sys
    from pathlib import Path

    import pandas as pd

    from baselines.crowdnav_rl.planner import CHECKPOINT_DIR

    ckpt = CHECKPOINT_DIR / f"{name}.pt"
    assert ckpt.exists() and ckpt.stat().st_size <= 5 * 2**20
    repo = Path(__file__).resolve().parents[1]
    out = subprocess.run([sys.executable, "-m", "bench.evaluate", f"planner={name}", "suite=random_crowd",
                          "suite.stop=2", "run.progress=false", f"hydra.run.dir={tmp_path}"], cwd=repo,
                         capture_output=True, text=True, timeout=300)
    assert out.returncode == 0, out.stderr[-3000:]
    df = pd.read_parquet(tmp_path / "episodes.parquet")
    assert len(df) == 2 and (df["outcome"] != "error").all()


def test_a_resume_drops_the_log_rows_after_its_saved_state(tmp_path):
    """A run killed after logging past its last saved state resumes at that state: the rows it logged later
    are removed (they are computed again), rows without a step stay."""
    from baselines.crowdnav_rl.logs import append_row, drop_rows_after, read_rows

    path = tmp_path / "val.csv"
    for step in (0, 50400, 100800, 151200):
        append_row(path, {"step": step, "val_sr": 0.5})
    append_row(path, {"step": "", "val_sr": 0.1})
    assert drop_rows_after(path, 100800) == 1
    assert [r["step"] for r in read_rows(path)] == ["0", "50400", "100800", ""]
    assert drop_rows_after(path, 100800) == 0 and drop_rows_after(tmp_path / "none.csv", 0) == 0


def test_a_resume_with_a_larger_validation_set_rescores_the_kept_network(tmp_path, capsys):
    """``val_episodes`` may change on a resume; the kept best.pt is then scored on the new scenes first, so
    later networks are compared with it on the same set."""
    from baselines.crowdnav_rl.evaluation import validate
    from baselines.crowdnav_rl.logs import read_rows
    from baselines.crowdnav_rl.policy import load_policy
    from baselines.crowdnav_rl.train import Trainer, train

    cfg = tiny_cfg(tmp_path)
    train(cfg)
    cfg.val_episodes, cfg.total_steps = 5, 20
    capsys.readouterr()
    trainer = Trainer(cfg)
    assert trainer.load_state()
    assert "rescored on 5 validation scenes" in capsys.readouterr().err
    policy, ckpt = load_policy(tmp_path / "dsrnn" / "best.pt")
    expected = validate(policy, trainer.validation_scenes(), trainer.sim_config, trainer.reward, trainer.ppo.gamma)
    assert trainer.best["val_episodes"] == ckpt["stats"]["val_episodes"] == 5
    assert trainer.best["val_sr"] == ckpt["stats"]["val_sr"] == expected["val_sr"]
    rescored = [r for r in read_rows(tmp_path / "dsrnn" / "val.csv") if r["rescored"] == "1"]
    assert len(rescored) == 1 and float(rescored[0]["val_sr"]) == expected["val_sr"]
    assert Trainer(cfg).load_state() and "rescored" not in capsys.readouterr().err  # once only


def test_a_row_with_a_new_key_adds_its_column(tmp_path):
    from baselines.crowdnav_rl.logs import append_row, read_rows

    path = tmp_path / "val.csv"
    append_row(path, {"step": 0, "val_sr": 0.5})
    append_row(path, {"step": 10, "val_sr": 0.6, "val_episodes": 300})
    assert read_rows(path) == [{"step": "0", "val_sr": "0.5", "val_episodes": ""},
                               {"step": "10", "val_sr": "0.6", "val_episodes": "300"}]


def test_a_run_may_start_from_a_checkpoint_of_the_same_network(tmp_path, capsys):
    """``init_from`` replaces the warm start by a checkpoint's network (the same weights, so the same first
    validation); a checkpoint of another size is refused before any work."""
    from baselines.crowdnav_rl.policy import load_policy
    from baselines.crowdnav_rl.train import train

    cfg = tiny_cfg(tmp_path)
    train(cfg)
    first = tmp_path / "dsrnn" / "best.pt"
    cfg.out_dir, cfg.init_from, cfg.total_steps, cfg.train_seed = str(tmp_path / "more"), str(first), 10, 300000
    capsys.readouterr()
    train(cfg)
    assert "starting from" in capsys.readouterr().err
    assert not (tmp_path / "more" / "bc.csv").exists()
    import pandas as pd

    start = pd.read_csv(tmp_path / "more" / "val.csv").iloc[0]
    _, ckpt = load_policy(first)
    assert start["step"] == 0
    assert (start["val_sr"], start["val_cr"]) == (ckpt["stats"]["val_sr"], ckpt["stats"]["val_cr"])
    cfg.out_dir = str(tmp_path / "other")
    cfg.rl_network.kwargs[next(iter(TINY["dsrnn"]))] += 1
    with pytest.raises(ValueError, match="init_from .* holds kwargs"):
        train(cfg)
    assert not (tmp_path / "other").exists()
