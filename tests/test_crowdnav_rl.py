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
                      mlp_hidden=16)}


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
    return inputs


@pytest.mark.parametrize("name", ["dsrnn"])
def test_padded_pedestrians_change_nothing(name):
    net = tiny(name)
    rng = np.random.default_rng(1)
    steps = [random_inputs(net.input_kind, 3, rng, n_real=4) for _ in range(5)]
    garbage = []
    for x in steps:
        y = {k: v.copy() for k, v in x.items()}
        for k in ("spatial_edges",):
            y[k][:, 4:] = rng.normal(scale=50.0, size=y[k][:, 4:].shape)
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
    other[0]["spatial_edges"][:, 0] += 1.0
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
