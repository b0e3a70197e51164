artefact: table4
title: 'Table IV: guidance, training and projection ablations on the 500 geometric scenes'
command: python -m bench.release --only table4
runs:
- python -m bench.evaluate -m experiment=table4_ablations suite=geometric hydra.sweep.dir=results/reference/table4
status: complete
episodes: 5000
planned_episodes: 5000
wall_time_s: 1719.3
checkpoints:
  baselines/crowdnav_rl/checkpoints/dsrnn.pt: 2b4f60b5c01477a8
  baselines/value_rl/checkpoints/cadrl.pt: 353c7b9a9ec84543
  baselines/value_rl/checkpoints/lstm_rl.pt: fe204499c4050d84
  baselines/value_rl/checkpoints/rgl.pt: 210167d5cfb0589e
  baselines/value_rl/checkpoints/sarl.pt: a8047a780f2347b3
  planners/sogudiff/checkpoints/sogudiff_default.pt: cac4f59e547eae55
  planners/sogudiff/checkpoints/sogudiff_joint.pt: 18eefea62cf365bf
  planners/sogudiff/checkpoints/sogudiff_pass.pt: e11ee9e124d8f268
pool_with: []
jobs:
  planner=sogudiff_joint_guidance,suite=geometric:
    episodes: 500
    planned: 500
    label: sogudiff ([-1]^4, joint guidance)
    config_hash: 36d312903cdb
    suite:
    - geometric
    commits:
    - 687b0af43831
    errors: 0
  planner=sogudiff_joint_train,suite=geometric:
    episodes: 500
    planned: 500
    label: sogudiff joint-train (group=+1, joint guidance)
    config_hash: 67b4ee421a97
    suite:
    - geometric
    commits:
    - 687b0af43831
    errors: 0
  planner=sogudiff_joint_train_per_axis,suite=geometric:
    episodes: 500
    planned: 500
    label: sogudiff joint-train (group=+1, per-axis guidance)
    config_hash: 080e995944da
    suite:
    - geometric
    commits:
    - 687b0af43831
    errors: 0
  planner=sogudiff_yield_w1,suite=geometric:
    episodes: 500
    planned: 500
    label: sogudiff (yield=+1, sum w=1)
    config_hash: d4e8e976e943
    suite:
    - geometric
    commits:
    - 687b0af43831
    errors: 0
  planner=sogudiff_yield_w3,suite=geometric:
    episodes: 500
    planned: 500
    label: sogudiff (yield=+1, sum w=3)
    config_hash: ff6195cfdbc6
    suite:
    - geometric
    commits:
    - 687b0af43831
    errors: 0
  planner=sogudiff_yield_w10,suite=geometric:
    episodes: 500
    planned: 500
    label: sogudiff (yield=+1, sum w=10)
    config_hash: 3f2b527f1f28
    suite:
    - geometric
    commits:
    - 687b0af43831
    errors: 0
  planner=sogudiff_expert_prox_m1,suite=geometric:
    episodes: 500
    planned: 500
    label: sogudiff_expert (prox=-1)
    config_hash: 71a4e082c203
    suite:
    - geometric
    commits:
    - 687b0af43831
    errors: 0
  planner=sogudiff_expert_pass_m1,suite=geometric:
    episodes: 500
    planned: 500
    label: sogudiff_expert (pass=-1)
    config_hash: cb698cb488dc
    suite:
    - geometric
    commits:
    - 687b0af43831
    errors: 0
  planner=sogudiff_expert_group_p1,suite=geometric:
    episodes: 500
    planned: 500
    label: sogudiff_expert (group=+1)
    config_hash: cc18aa038923
    suite:
    - geometric
    commits:
    - 687b0af43831
    errors: 0
  planner=sogudiff_no_projection,suite=geometric:
    episodes: 500
    planned: 500
    label: sogudiff (neutral, no projection)
    config_hash: 40d5f18553db
    suite:
    - geometric
    commits:
    - 687b0af43831
    errors: 0
sessions:
- started: '2026-12-18T03:41:36+00:00'
  commit: 687b0af43831
  machine:
    cpu: AMD EPYC
    cores: 2
    isa:
    - avx2
    python: 3.11.7
    torch: 2.13.0+cpu
    numpy: 2.4.6
  wall_time_s: 861.2
  failed: true
- started: '2026-12-18T07:16:49+00:00'
  commit: 687b0af43831
  machine:
    cpu: AMD EPYC
    cores: 2
    isa:
    - avx2
    python: 3.11.7
    torch: 2.13.0+cpu
    numpy: 2.4.6
  wall_time_s: 858.1
