artefact: deploy
title: SoGuDiff with the deployment options (planner=sogudiff_deploy), neutral, on random_crowd and geometric
command: python -m bench.release --only deploy
runs:
- python -m bench.evaluate -m planner=sogudiff_deploy suite=random_crowd,geometric hydra.sweep.dir=results/reference/deploy
status: complete
episodes: 1000
planned_episodes: 1000
wall_time_s: 1557.8
checkpoints:
  baselines/crowdnav_rl/checkpoints/dsrnn.pt: 2f1261cc829d1e89
  baselines/crowdnav_rl/checkpoints/height.pt: ed34222404dd4ccf
  baselines/crowdnav_rl/checkpoints/navistar.pt: e0b324945f698539
  baselines/value_rl/checkpoints/cadrl.pt: 353c7b9a9ec84543
  baselines/value_rl/checkpoints/lstm_rl.pt: fe204499c4050d84
  baselines/value_rl/checkpoints/rgl.pt: 210167d5cfb0589e
  baselines/value_rl/checkpoints/sarl.pt: a8047a780f2347b3
  planners/sogudiff/checkpoints/sogudiff_default.pt: cac4f59e547eae55
  planners/sogudiff/checkpoints/sogudiff_joint.pt: 18eefea62cf365bf
  planners/sogudiff/checkpoints/sogudiff_pass.pt: e11ee9e124d8f268
pool_with: []
jobs:
  planner=sogudiff_deploy,suite=random_crowd:
    episodes: 500
    planned: 500
    label: sogudiff (neutral)
    config_hash: ad678cba512a
    suite:
    - random_crowd
    commits:
    - 687b0af43831
    errors: 0
  planner=sogudiff_deploy,suite=geometric:
    episodes: 500
    planned: 500
    label: sogudiff (neutral)
    config_hash: ad678cba512a
    suite:
    - geometric
    commits:
    - 687b0af43831
    errors: 0
sessions:
- started: '2026-12-18T08:41:23+00:00'
  commit: 687b0af43831
  machine:
    cpu: AMD EPYC
    cores: 2
    isa:
    - avx2
    python: 3.11.7
    torch: 2.13.0+cpu
    numpy: 2.4.6
  wall_time_s: 1557.8
  episodes_added: 1000
