"""Every experiment preset runs the jobs it ran when the sweeps named ``+variant=`` configs, with the same
resolved planner configs (so the same config hashes), and every planner config resolves as it did.

The expected values were computed once from the variant-based configuration (commit 5e4d52a, before
``conf/variant/`` was removed) by expanding each preset's sweep the way Hydra's sweeper does and composing
every job: for each job the planner config it started from, the dotted keys of its whole job config
(Hydra's own keys left out) that differ from that planner config's plain job, and the sha256 of its resolved
planner YAML (the text the evaluator hashes, key order included).  ``BASES`` pins those plain jobs, so the
reconstruction ``BASES job + differing keys`` is the old job itself.

Classes that moved to another module since (:data:`MOVED`) are mapped back to their old import path before
the comparison: their configs' hashes changed with the path, everything else must not.
"""

from __future__ import annotations

import copy
import hashlib
import json
from pathlib import Path

import pytest
from hydra import compose, initialize_config_dir
from hydra._internal.config_loader_impl import ConfigLoaderImpl
from hydra.core.global_hydra import GlobalHydra
from hydra.core.override_parser.overrides_parser import OverridesParser
from omegaconf import OmegaConf

from bench.evaluate import register_resolvers
from hydra_plugins.sogudiff_bench_sweeper.union_sweeper import union_jobs

CONF = Path(__file__).resolve().parent.parent / "conf"

#: the resolved planner config of each planner config (sha256 of its YAML, key order included; the
#: evaluator's config hash is taken of this text) and of its whole job without Hydra's own keys
BASES = {
    'cadrl': ('ba3275e7de9971ba', '0d1053960874675a'),
    'lstm_rl': ('7c1b1036d47c354a', '91235d3248b21eee'),
    'mpc_cvmm': ('5f7d222ced16418a', '6c2be21929c585f3'),
    'orca': ('2a29978e81d1a9f0', '76ed5d471de5d35f'),
    'rgl': ('0491708d1db24811', '2393dca6ef856b5c'),
    'sarl': ('b4eb8792ce11f9bf', '6b77df5d69626d0b'),
    'sfm': ('62caa9c5e7b80d85', 'b433f8cef18b9cba'),
    'sicnav': ('474a7b8a4628f68a', '2c2deb143851cd95'),
    'sicnav_np': ('db48fd9485326dad', '260f0d3522669ede'),
    'sogudiff': ('2b46d320440070fb', '3081a16d94318650'),
    'sogudiff_deploy': ('f2a81dbab5aa3f55', 'be58cb919c1b3805'),
    'sogudiff_expert': ('3f289ce0cfed7941', '373aa336c049ef73'),
    'straight': ('4811eeb5a947d0b0', '56d1a60a414a5ac0'),
}

#: preset -> (keys common to its jobs, run.seed values, jobs); a job is (planner config it started from,
#: its dotted keys that differ from that config's job, sha256 of its planner YAML)
PRESETS = {
    'expert_styles': ({'name': 'expert_styles', 'run.save_logs': True, 'planner.style.yield': 0, 'planner.style.group': 0, 'suite.name': 'geometric'}, [0], [
        ('sogudiff_expert', {'planner.style.prox': 0, 'planner.style.pass': 0}, '66e83b8b4444a830'),
        ('sogudiff_expert', {'planner.style.prox': -1, 'planner.style.pass': 0}, 'a3fd8eab2373bab0'),
        ('sogudiff_expert', {'planner.style.prox': 1, 'planner.style.pass': 0}, '7e622081f1db39b0'),
        ('sogudiff_expert', {'planner.style.prox': 0, 'planner.style.pass': -1}, '40bdb9e9cad265a3'),
        ('sogudiff_expert', {'planner.style.prox': 0, 'planner.style.pass': 1}, '4456bde35ff9318a'),
    ]),
    'fig_compose': ({'name': 'fig_compose', 'figure': 'compose', 'run.save_logs': True, 'suite.name': 'geometric_fig4'}, list(range(10)), [
        ('sogudiff', {'planner.style.prox': 0, 'planner.style.pass': 0, 'planner.style.yield': 0, 'planner.style.group': 0}, 'c4f67245e050db4b'),
        ('sogudiff', {'planner.style.prox': -1, 'planner.style.pass': 0, 'planner.style.yield': 0, 'planner.style.group': 1}, '366b39956e4cbc07'),
        ('sogudiff', {'planner.style.prox': 0, 'planner.style.pass': 1, 'planner.style.yield': 1, 'planner.style.group': 0}, 'e291c816aa5fe9f3'),
        ('sogudiff', {'planner.style.prox': 1, 'planner.style.pass': -1, 'planner.style.yield': -1, 'planner.style.group': 0}, '3c45ffbb14877f03'),
        ('sogudiff', {'planner.style.prox': 0, 'planner.style.pass': -1, 'planner.style.yield': 1, 'planner.style.group': -1}, '7d51d1076fd3f9ea'),
        ('sogudiff', {'planner.style.prox': 1, 'planner.style.pass': 1, 'planner.style.yield': 1, 'planner.style.group': 1}, '90449fe617dfe077'),
        ('sogudiff', {'planner.style.prox': -1, 'planner.style.pass': -1, 'planner.style.yield': -1, 'planner.style.group': -1}, '0059cd1b51d829b9'),
    ]),
    'fig_sweep': ({'name': 'fig_sweep', 'figure': 'sweep', 'run.save_logs': True, 'suite.name': 'geometric_fig4'}, list(range(10)), [
        ('sogudiff', {'planner.style.prox': 0, 'planner.style.pass': 0, 'planner.style.yield': 0, 'planner.style.group': 0}, 'c4f67245e050db4b'),
        ('sogudiff', {'planner.style.prox': -1, 'planner.style.pass': 0, 'planner.style.yield': 0, 'planner.style.group': 0}, '82a98e3ecb0cd072'),
        ('sogudiff', {'planner.style.prox': -0.5, 'planner.style.pass': 0, 'planner.style.yield': 0, 'planner.style.group': 0}, '0f67f138a145b2f8'),
        ('sogudiff', {'planner.style.prox': 0.5, 'planner.style.pass': 0, 'planner.style.yield': 0, 'planner.style.group': 0}, 'b0b6691ef6efdb49'),
        ('sogudiff', {'planner.style.prox': 1, 'planner.style.pass': 0, 'planner.style.yield': 0, 'planner.style.group': 0}, 'a7a827be0a0972bc'),
        ('sogudiff', {'planner.style.prox': 0, 'planner.style.pass': -1, 'planner.style.yield': 0, 'planner.style.group': 0}, '60a1d79b2d17495b'),
        ('sogudiff', {'planner.style.prox': 0, 'planner.style.pass': -0.5, 'planner.style.yield': 0, 'planner.style.group': 0}, '3aeb7010079fed27'),
        ('sogudiff', {'planner.style.prox': 0, 'planner.style.pass': 0.5, 'planner.style.yield': 0, 'planner.style.group': 0}, '2b69932a4b2d52b5'),
        ('sogudiff', {'planner.style.prox': 0, 'planner.style.pass': 1, 'planner.style.yield': 0, 'planner.style.group': 0}, '077ca00b8c58ae84'),
        ('sogudiff', {'planner.style.prox': 0, 'planner.style.pass': 0, 'planner.style.yield': -1, 'planner.style.group': 0}, 'f96a0cffd77cef45'),
        ('sogudiff', {'planner.style.prox': 0, 'planner.style.pass': 0, 'planner.style.yield': -0.5, 'planner.style.group': 0}, 'e4731db030632b11'),
        ('sogudiff', {'planner.style.prox': 0, 'planner.style.pass': 0, 'planner.style.yield': 0.5, 'planner.style.group': 0}, '78a181613163d6ec'),
        ('sogudiff', {'planner.style.prox': 0, 'planner.style.pass': 0, 'planner.style.yield': 1, 'planner.style.group': 0}, 'd02cc0be1ed88128'),
        ('sogudiff', {'planner.style.prox': 0, 'planner.style.pass': 0, 'planner.style.yield': 0, 'planner.style.group': -1}, '6f31b886de0ba09e'),
        ('sogudiff', {'planner.style.prox': 0, 'planner.style.pass': 0, 'planner.style.yield': 0, 'planner.style.group': -0.5}, '59d4a7d3ced577c2'),
        ('sogudiff', {'planner.style.prox': 0, 'planner.style.pass': 0, 'planner.style.yield': 0, 'planner.style.group': 0.5}, '589498245183c7b4'),
        ('sogudiff', {'planner.style.prox': 0, 'planner.style.pass': 0, 'planner.style.yield': 0, 'planner.style.group': 1}, 'ece0c925f2ad6954'),
    ]),
    'pareto_prox': ({'name': 'pareto_prox'}, [0], [
        ('sogudiff', {'planner.style.prox': -1.0}, 'b3af88bb6a31a48f'),
        ('sogudiff', {'planner.style.prox': -0.75}, 'b560bad9503a0870'),
        ('sogudiff', {'planner.style.prox': -0.5}, 'e155d54455f84991'),
        ('sogudiff', {'planner.style.prox': -0.25}, '00ae4f74b5fb0826'),
        ('sogudiff', {}, '2b46d320440070fb'),
        ('sogudiff', {'planner.style.prox': 0.25}, '9f32e5f02bce4481'),
        ('sogudiff', {'planner.style.prox': 0.5}, 'fae029cb60eec5d0'),
        ('sogudiff', {'planner.style.prox': 0.75}, '5a37860ec567ac39'),
        ('sogudiff', {'planner.style.prox': 1.0}, 'b57a49f176cb3be5'),
        ('sfm', {}, '62caa9c5e7b80d85'),
        ('orca', {}, '2a29978e81d1a9f0'),
        ('cadrl', {}, 'ba3275e7de9971ba'),
        ('lstm_rl', {}, '7c1b1036d47c354a'),
        ('sarl', {}, 'b4eb8792ce11f9bf'),
        ('rgl', {}, '0491708d1db24811'),
        ('sicnav', {}, '474a7b8a4628f68a'),
        ('sicnav', {'label': 'sicnav (non-reactive lower level)', 'planner.robot_in_lower_level': False}, '711883f28ce2f44d'),
        ('sicnav_np', {}, 'db48fd9485326dad'),
        ('mpc_cvmm', {}, '5f7d222ced16418a'),
    ]),
    'smoke': ({'name': 'smoke', 'run.progress': False, 'suite.stop': 3}, [0], [
        ('sogudiff', {}, '2b46d320440070fb'),
        ('sogudiff_expert', {}, '3f289ce0cfed7941'),
        ('sfm', {}, '62caa9c5e7b80d85'),
        ('orca', {}, '2a29978e81d1a9f0'),
        ('cadrl', {}, 'ba3275e7de9971ba'),
        ('lstm_rl', {}, '7c1b1036d47c354a'),
        ('sarl', {}, 'b4eb8792ce11f9bf'),
        ('rgl', {}, '0491708d1db24811'),
        ('sicnav', {}, '474a7b8a4628f68a'),
        ('sicnav', {'label': 'sicnav (non-reactive lower level)', 'planner.robot_in_lower_level': False}, '711883f28ce2f44d'),
        ('sicnav_np', {}, 'db48fd9485326dad'),
        ('mpc_cvmm', {}, '5f7d222ced16418a'),
        ('dsrnn', {}, '3d0fe027c87d4e65'),
        ('height', {}, 'ecc31bfbccc62f35'),
        ('navistar', {}, '86025b01616635b6'),
        ('straight', {}, '4811eeb5a947d0b0'),
    ]),
    'table1': ({'name': 'table1'}, [0], [
        ('sogudiff', {}, '2b46d320440070fb'),
        ('sfm', {}, '62caa9c5e7b80d85'),
        ('orca', {}, '2a29978e81d1a9f0'),
        ('cadrl', {}, 'ba3275e7de9971ba'),
        ('lstm_rl', {}, '7c1b1036d47c354a'),
        ('sarl', {}, 'b4eb8792ce11f9bf'),
        ('rgl', {}, '0491708d1db24811'),
        ('sicnav', {}, '474a7b8a4628f68a'),
        ('sicnav', {'label': 'sicnav (non-reactive lower level)', 'planner.robot_in_lower_level': False}, '711883f28ce2f44d'),
        ('sicnav_np', {}, 'db48fd9485326dad'),
        ('mpc_cvmm', {}, '5f7d222ced16418a'),
        ('dsrnn', {}, '3d0fe027c87d4e65'),
        ('height', {}, 'ecc31bfbccc62f35'),
        ('navistar', {}, '86025b01616635b6'),
    ]),
    'table1_baselines': ({'name': 'table1_baselines'}, [0], [
        ('sfm', {}, '62caa9c5e7b80d85'),
        ('orca', {}, '2a29978e81d1a9f0'),
        ('cadrl', {}, 'ba3275e7de9971ba'),
        ('lstm_rl', {}, '7c1b1036d47c354a'),
        ('sarl', {}, 'b4eb8792ce11f9bf'),
        ('rgl', {}, '0491708d1db24811'),
        ('sicnav', {}, '474a7b8a4628f68a'),
        ('sicnav', {'label': 'sicnav (non-reactive lower level)', 'planner.robot_in_lower_level': False}, '711883f28ce2f44d'),
        ('sicnav_np', {}, 'db48fd9485326dad'),
        ('mpc_cvmm', {}, '5f7d222ced16418a'),
        ('dsrnn', {}, '3d0fe027c87d4e65'),
        ('height', {}, 'ecc31bfbccc62f35'),
        ('navistar', {}, '86025b01616635b6'),
    ]),
    'table1_eth_ucy': ({'name': 'table1_eth_ucy', 'suite.name': 'eth_ucy'}, [0], [
        ('sogudiff', {'suite.mode': 'replay'}, '2b46d320440070fb'),
        ('sfm', {'suite.mode': 'replay'}, '62caa9c5e7b80d85'),
        ('orca', {'suite.mode': 'replay'}, '2a29978e81d1a9f0'),
        ('cadrl', {'suite.mode': 'replay'}, 'ba3275e7de9971ba'),
        ('lstm_rl', {'suite.mode': 'replay'}, '7c1b1036d47c354a'),
        ('sarl', {'suite.mode': 'replay'}, 'b4eb8792ce11f9bf'),
        ('rgl', {'suite.mode': 'replay'}, '0491708d1db24811'),
        ('sicnav', {'suite.mode': 'replay'}, '474a7b8a4628f68a'),
        ('sicnav_nonreactive', {'suite.mode': 'replay'}, '711883f28ce2f44d'),
        ('sicnav_np', {'suite.mode': 'replay'}, 'db48fd9485326dad'),
        ('mpc_cvmm', {'suite.mode': 'replay'}, '5f7d222ced16418a'),
        ('dsrnn', {'suite.mode': 'replay'}, '3d0fe027c87d4e65'),
        ('height', {'suite.mode': 'replay'}, 'ecc31bfbccc62f35'),
        ('navistar', {'suite.mode': 'replay'}, '86025b01616635b6'),
        ('sogudiff', {'suite.mode': 'orca_seeded'}, '2b46d320440070fb'),
        ('sfm', {'suite.mode': 'orca_seeded'}, '62caa9c5e7b80d85'),
        ('orca', {'suite.mode': 'orca_seeded'}, '2a29978e81d1a9f0'),
        ('cadrl', {'suite.mode': 'orca_seeded'}, 'ba3275e7de9971ba'),
        ('lstm_rl', {'suite.mode': 'orca_seeded'}, '7c1b1036d47c354a'),
        ('sarl', {'suite.mode': 'orca_seeded'}, 'b4eb8792ce11f9bf'),
        ('rgl', {'suite.mode': 'orca_seeded'}, '0491708d1db24811'),
        ('sicnav', {'suite.mode': 'orca_seeded'}, '474a7b8a4628f68a'),
        ('sicnav_nonreactive', {'suite.mode': 'orca_seeded'}, '711883f28ce2f44d'),
        ('sicnav_np', {'suite.mode': 'orca_seeded'}, 'db48fd9485326dad'),
        ('mpc_cvmm', {'suite.mode': 'orca_seeded'}, '5f7d222ced16418a'),
        ('dsrnn', {'suite.mode': 'orca_seeded'}, '3d0fe027c87d4e65'),
        ('height', {'suite.mode': 'orca_seeded'}, 'ecc31bfbccc62f35'),
        ('navistar', {'suite.mode': 'orca_seeded'}, '86025b01616635b6'),
    ]),
    'table2_single_axis': ({'name': 'table2_single_axis', 'suite.name': 'geometric_100'}, [0], [
        ('sogudiff', {'planner.style.prox': 0, 'planner.style.pass': 0, 'planner.style.yield': 0, 'planner.style.group': 0}, 'c4f67245e050db4b'),
        ('sogudiff', {'planner.style.prox': -1, 'planner.style.pass': 0, 'planner.style.yield': 0, 'planner.style.group': 0}, '82a98e3ecb0cd072'),
        ('sogudiff', {'planner.style.prox': -0.5, 'planner.style.pass': 0, 'planner.style.yield': 0, 'planner.style.group': 0}, '0f67f138a145b2f8'),
        ('sogudiff', {'planner.style.prox': 0.5, 'planner.style.pass': 0, 'planner.style.yield': 0, 'planner.style.group': 0}, 'b0b6691ef6efdb49'),
        ('sogudiff', {'planner.style.prox': 1, 'planner.style.pass': 0, 'planner.style.yield': 0, 'planner.style.group': 0}, 'a7a827be0a0972bc'),
        ('sogudiff', {'planner.style.prox': 0, 'planner.style.pass': -1, 'planner.style.yield': 0, 'planner.style.group': 0}, '60a1d79b2d17495b'),
        ('sogudiff', {'planner.style.prox': 0, 'planner.style.pass': -0.5, 'planner.style.yield': 0, 'planner.style.group': 0}, '3aeb7010079fed27'),
        ('sogudiff', {'planner.style.prox': 0, 'planner.style.pass': 0.5, 'planner.style.yield': 0, 'planner.style.group': 0}, '2b69932a4b2d52b5'),
        ('sogudiff', {'planner.style.prox': 0, 'planner.style.pass': 1, 'planner.style.yield': 0, 'planner.style.group': 0}, '077ca00b8c58ae84'),
        ('sogudiff', {'planner.style.prox': 0, 'planner.style.pass': 0, 'planner.style.yield': -1, 'planner.style.group': 0}, 'f96a0cffd77cef45'),
        ('sogudiff', {'planner.style.prox': 0, 'planner.style.pass': 0, 'planner.style.yield': -0.5, 'planner.style.group': 0}, 'e4731db030632b11'),
        ('sogudiff', {'planner.style.prox': 0, 'planner.style.pass': 0, 'planner.style.yield': 0.5, 'planner.style.group': 0}, '78a181613163d6ec'),
        ('sogudiff', {'planner.style.prox': 0, 'planner.style.pass': 0, 'planner.style.yield': 1, 'planner.style.group': 0}, 'd02cc0be1ed88128'),
        ('sogudiff', {'planner.style.prox': 0, 'planner.style.pass': 0, 'planner.style.yield': 0, 'planner.style.group': -1}, '6f31b886de0ba09e'),
        ('sogudiff', {'planner.style.prox': 0, 'planner.style.pass': 0, 'planner.style.yield': 0, 'planner.style.group': -0.5}, '59d4a7d3ced577c2'),
        ('sogudiff', {'planner.style.prox': 0, 'planner.style.pass': 0, 'planner.style.yield': 0, 'planner.style.group': 0.5}, '589498245183c7b4'),
        ('sogudiff', {'planner.style.prox': 0, 'planner.style.pass': 0, 'planner.style.yield': 0, 'planner.style.group': 1}, 'ece0c925f2ad6954'),
    ]),
    'table3_composition': ({'name': 'table3_composition', 'suite.name': 'geometric_100'}, [0], [
        ('sogudiff', {'planner.style.prox': -1, 'planner.style.pass': 0, 'planner.style.yield': 0, 'planner.style.group': 1}, '366b39956e4cbc07'),
        ('sogudiff', {'planner.style.prox': 0, 'planner.style.pass': 1, 'planner.style.yield': 1, 'planner.style.group': 0}, 'e291c816aa5fe9f3'),
        ('sogudiff', {'planner.style.prox': 1, 'planner.style.pass': -1, 'planner.style.yield': -1, 'planner.style.group': 0}, '3c45ffbb14877f03'),
        ('sogudiff', {'planner.style.prox': 0, 'planner.style.pass': -1, 'planner.style.yield': 1, 'planner.style.group': -1}, '7d51d1076fd3f9ea'),
        ('sogudiff', {'planner.style.prox': 1, 'planner.style.pass': 1, 'planner.style.yield': 1, 'planner.style.group': 1}, '90449fe617dfe077'),
        ('sogudiff', {'planner.style.prox': -1, 'planner.style.pass': -1, 'planner.style.yield': -1, 'planner.style.group': -1}, '0059cd1b51d829b9'),
    ]),
    'table4_ablations': ({'name': 'table4_ablations', 'suite.name': 'geometric_100'}, [0], [
        ('sogudiff', {'label': 'sogudiff ([-1]^4, joint guidance)', 'planner.style.prox': -1.0, 'planner.style.pass': -1.0, 'planner.style.yield': -1.0, 'planner.style.group': -1.0, 'planner.guidance_mode': 'joint'}, 'f526db4d8ba3ce22'),
        ('sogudiff', {'label': 'sogudiff joint-train (group=+1, joint guidance)', 'planner.checkpoint': 'planners/sogudiff/checkpoints/sogudiff_joint.pt', 'planner.style.group': 1.0, 'planner.guidance_mode': 'joint'}, '29b2f643ef814f7f'),
        ('sogudiff', {'label': 'sogudiff joint-train (group=+1, per-axis guidance)', 'planner.checkpoint': 'planners/sogudiff/checkpoints/sogudiff_joint.pt', 'planner.style.group': 1.0}, '57cf77e35afc75e2'),
        ('sogudiff', {'label': 'sogudiff (yield=+1, sum w=1)', 'planner.style.yield': 1.0, 'planner.style_weight': 1.0}, '4b412244eee1eff2'),
        ('sogudiff', {'label': 'sogudiff (yield=+1, sum w=3)', 'planner.style.yield': 1.0, 'planner.style_weight': 3.0}, 'cd8f7d742563042a'),
        ('sogudiff', {'label': 'sogudiff (yield=+1, sum w=10)', 'planner.style.yield': 1.0, 'planner.style_weight': 10.0}, '99d6d96dccbeca30'),
        ('sogudiff_expert', {'planner.style.prox': -1.0}, '0d47caf792bf4aa6'),
        ('sogudiff_expert', {'planner.style.pass': -1.0}, 'ccad70fde4337d01'),
        ('sogudiff_expert', {'planner.style.group': 1.0}, '68d8007776dd9b5d'),
        ('sogudiff', {'label': 'sogudiff (neutral, no projection)', 'planner.use_projection': False}, 'f862a16dcd67c168'),
    ]),
}


#: ``_target_`` paths changed by moves of the code since the expected values were taken: new -> old
MOVED = {"planners.sogudiff.expert.online_expert.OnlineExpertPlanner":
         "planners.sogudiff.online_expert.OnlineExpertPlanner"}


def _canon(x) -> str:
    return json.dumps(x, sort_keys=True)


def _yaml_hash(node) -> str:
    return hashlib.sha256(OmegaConf.to_yaml(node, resolve=True).encode()).hexdigest()[:16]


@pytest.fixture(scope="module")
def composer():
    """compose(overrides) -> (planner choice, job config as a dict, planner YAML hash).  Jobs that share their
    config-group choices are composed once; their value overrides are then applied with the function Hydra's
    own composition applies them with (checked against a full compose below)."""
    register_resolvers()
    parser = OverridesParser.create()
    cache = {}

    def groups_and_values(overrides):
        parsed = parser.parse_overrides(list(overrides))
        is_group = [("/" in o.key_or_group or (CONF / o.key_or_group).is_dir()) for o in parsed]
        return ([o.input_line for o, g in zip(parsed, is_group) if g],
                [o for o, g in zip(parsed, is_group) if not g])

    def result(cfg):
        choice = cfg.hydra.runtime.choices.planner
        OmegaConf.set_struct(cfg, False)
        del cfg["hydra"]
        if cfg.planner.get("_target_") in MOVED:
            cfg.planner._target_ = MOVED[cfg.planner._target_]
        return choice, OmegaConf.to_container(cfg, resolve=True), _yaml_hash(cfg.planner)

    def full(overrides):
        return result(compose("evaluate", overrides=list(overrides), return_hydra_config=True))

    def fast(overrides):
        group, values = groups_and_values(overrides)
        key = tuple(sorted(group))
        if key not in cache:
            cache[key] = compose("evaluate", overrides=list(key), return_hydra_config=True)
        cfg = copy.deepcopy(cache[key])
        ConfigLoaderImpl._apply_overrides_to_config(values, cfg)
        return result(cfg)

    GlobalHydra.instance().clear()
    with initialize_config_dir(config_dir=str(CONF), version_base="1.3"):
        yield fast, full
    GlobalHydra.instance().clear()


def preset_jobs(name: str, full) -> list[list[str]]:
    """The override lists of every job of ``-m experiment=<name>``, expanded as the preset's sweeper does."""
    hydra_cfg = compose("evaluate", overrides=[f"experiment={name}"], return_hydra_config=True).hydra
    sweeper = hydra_cfg.sweeper
    params = OmegaConf.to_container(sweeper.params) if sweeper.get("params") else None
    union = OmegaConf.to_container(sweeper.union) if sweeper.get("union") else []
    assert union or sweeper._target_.endswith("BasicSweeper")
    return union_jobs(union, params, [f"experiment={name}"], OverridesParser.create())


def _flat(d: dict, pre: str = "") -> dict:
    out = {}
    for k, v in d.items():
        if isinstance(v, dict) and v:
            out.update(_flat(v, f"{pre}{k}."))
        else:
            out[f"{pre}{k}"] = v
    return out


def _apply(job: dict, dotted: dict) -> dict:
    job = copy.deepcopy(job)
    for key, value in dotted.items():
        *path, last = key.split(".")
        node = job
        for p in path:
            node = node.setdefault(p, {})
        node[last] = value
    return job


def test_planner_configs_resolve_as_before(composer):
    """Each planner config that existed before resolves to the same planner config (the same YAML text, so the
    same config hash of its results) and the same job."""
    _, full = composer
    for name, (planner_hash, job_hash) in BASES.items():
        _, job, got = full([f"planner={name}"])
        assert (got, hashlib.sha256(_canon(job).encode()).hexdigest()[:16]) == (planner_hash, job_hash), name


def test_every_preset_is_covered():
    assert sorted(p.stem for p in (CONF / "experiment").glob("*.yaml")) == sorted(PRESETS)
    assert not (CONF / "variant").exists()


@pytest.mark.parametrize("name", sorted(PRESETS))
def test_preset_runs_the_same_jobs(composer, name):
    fast, full = composer
    common, seeds, jobs = PRESETS[name]
    base_jobs = {base: full([f"planner={base}"])[1] for base in {b for b, _, _ in jobs}}
    expected = sorted(_canon(_apply(base_jobs[base], {**common, **diff, **({"run.seed": s} if s else {})}))
                      for base, diff, _ in jobs for s in seeds)
    expected_hashes = sorted(h for _, _, h in jobs for _ in seeds)
    overrides = preset_jobs(name, full)
    got = [fast(o) for o in overrides]
    for check in (overrides[0], overrides[-1]):  # the shortcut composes what Hydra composes
        assert fast(check)[1:] == full(check)[1:]
    assert len(got) == len(expected)
    assert sorted(_canon(job) for _, job, _ in got) == expected
    assert sorted(h for _, _, h in got) == expected_hashes


def test_the_new_planner_configs_state_only_what_differs():
    """The SICNav variants and the ablation rows inherit their planner through ``defaults:``."""
    for name in ("sicnav_np", "mpc_cvmm", "sicnav_nonreactive"):
        text = (CONF / "planner" / f"{name}.yaml").read_text()
        assert "  - sicnav" in text and "_target_" not in text and len(text.splitlines()) < 15, name
    for path in (CONF / "planner").glob("sogudiff_*.yaml"):
        if path.stem not in ("sogudiff_expert",):
            assert "defaults:" in path.read_text() and "_target_" not in path.read_text(), path.name


def test_union_sweeper_runs_each_part_once(tmp_path):
    """A real multirun with ``hydra/sweeper=union``: each part's product, the command line added to all."""
    import os
    import subprocess
    import sys

    union = "hydra.sweeper.union=[{planner: straight, suite.start: 1}, {planner: 'orca,straight'}]"
    out = subprocess.run([sys.executable, "-m", "bench.evaluate", "-m", "hydra/sweeper=union", union, "suite.stop=2",
                          "run.progress=false", "run.report=false", f"hydra.sweep.dir={tmp_path}"],
                         cwd=CONF.parent, capture_output=True, text=True, timeout=300,
                         env={**os.environ, "HYDRA_FULL_ERROR": "1"})
    assert out.returncode == 0, out.stderr[-3000:]
    jobs = sorted(p.parent.name for p in tmp_path.glob("*/episodes.parquet"))
    assert jobs == ["planner=orca,suite.stop=2", "planner=straight,suite.start=1,suite.stop=2",
                    "planner=straight,suite.stop=2"]
