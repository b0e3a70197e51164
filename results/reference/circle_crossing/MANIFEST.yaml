artefact: circle_crossing
title: 'The baselines out of their training distribution: CrowdNav''s circle_crossing (5 pedestrians through the centre)'
command: python -m bench.release --only circle_crossing
runs:
- python -m bench.evaluate -m planner=orca,sfm,cadrl,lstm_rl,sarl,rgl suite=circle_crossing hydra.sweep.dir=results/reference/circle_crossing
status: complete
episodes: 3000
planned_episodes: 3000
wall_time_s: 638.3
checkpoints:
  baselines/value_rl/checkpoints/cadrl.pt: 353c7b9a9ec84543
  baselines/value_rl/checkpoints/lstm_rl.pt: fe204499c4050d84
  baselines/value_rl/checkpoints/rgl.pt: 210167d5cfb0589e
  baselines/value_rl/checkpoints/sarl.pt: a8047a780f2347b3
  planners/sogudiff/checkpoints/sogudiff_default.pt: cac4f59e547eae55
  planners/sogudiff/checkpoints/sogudiff_joint.pt: 18eefea62cf365bf
  planners/sogudiff/checkpoints/sogudiff_pass.pt: e11ee9e124d8f268
pool_with: []
jobs:
  planner=orca,suite=circle_crossing:
    episodes: 500
    planned: 500
    label: orca
    config_hash: 41916f2f80b0
    suite:
    - circle_crossing
    commits:
    - 47d26e347186
    errors: 0
  planner=sfm,suite=circle_crossing:
    episodes: 500
    planned: 500
    label: sfm
    config_hash: b33057835512
    suite:
    - circle_crossing
    commits:
    - 47d26e347186
    errors: 0
  planner=cadrl,suite=circle_crossing:
    episodes: 500
    planned: 500
    label: cadrl
    config_hash: 19eb7dcf67a7
    suite:
    - circle_crossing
    commits:
    - 47d26e347186
    errors: 0
  planner=lstm_rl,suite=circle_crossing:
    episodes: 500
    planned: 500
    label: lstm_rl
    config_hash: 5d205bd4de80
    suite:
    - circle_crossing
    commits:
    - 47d26e347186
    errors: 0
  planner=sarl,suite=circle_crossing:
    episodes: 500
    planned: 500
    label: sarl
    config_hash: 4586e879206d
    suite:
    - circle_crossing
    commits:
    - 47d26e347186
    errors: 0
  planner=rgl,suite=circle_crossing:
    episodes: 500
    planned: 500
    label: rgl
    config_hash: c600f29bf647
    suite:
    - circle_crossing
    commits:
    - 47d26e347186
    errors: 0
sessions:
- started: '2026-12-17T20:30:20+00:00'
  commit: 47d26e347186
  machine:
    cpu: AMD EPYC
    cores: 2
    isa:
    - avx2
    python: 3.11.7
    torch: 2.13.0+cpu
    numpy: 2.4.6
  wall_time_s: 638.3
