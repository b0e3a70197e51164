artefact: table1
title: 'Table I: every planner on the 500 random_crowd scenes'
command: python -m bench.release --only table1
runs:
- python -m bench.evaluate -m experiment=table1 hydra.sweep.dir=results/reference/table1
status: complete
episodes: 7000
planned_episodes: 7000
wall_time_s: 2882.6
checkpoints:
  baselines/crowdnav_rl/checkpoints/dsrnn.pt: 726144e2f9211a6c
  baselines/crowdnav_rl/checkpoints/height.pt: a1f3cffbb79f926c
  baselines/crowdnav_rl/checkpoints/navistar.pt: 98cd2ce66dc686a8
  baselines/value_rl/checkpoints/cadrl.pt: 353c7b9a9ec84543
  baselines/value_rl/checkpoints/lstm_rl.pt: fe204499c4050d84
  baselines/value_rl/checkpoints/rgl.pt: 210167d5cfb0589e
  baselines/value_rl/checkpoints/sarl.pt: a8047a780f2347b3
  planners/sogudiff/checkpoints/sogudiff_default.pt: cac4f59e547eae55
  planners/sogudiff/checkpoints/sogudiff_joint.pt: 18eefea62cf365bf
  planners/sogudiff/checkpoints/sogudiff_pass.pt: e11ee9e124d8f268
pool_with: []
jobs:
  planner=sogudiff:
    episodes: 500
    planned: 500
    label: sogudiff (neutral)
    config_hash: 0bdbe819a514
    suite:
    - random_crowd
    commits:
    - 5e4d52a52d72
    errors: 0
  planner=sfm:
    episodes: 500
    planned: 500
    label: sfm
    config_hash: b33057835512
    suite:
    - random_crowd
    commits:
    - e8039de9e958
    errors: 0
  planner=orca:
    episodes: 500
    planned: 500
    label: orca
    config_hash: 41916f2f80b0
    suite:
    - random_crowd
    commits:
    - e8039de9e958
    errors: 0
  planner=cadrl:
    episodes: 500
    planned: 500
    label: cadrl
    config_hash: 19eb7dcf67a7
    suite:
    - random_crowd
    commits:
    - e8039de9e958
    errors: 0
  planner=lstm_rl:
    episodes: 500
    planned: 500
    label: lstm_rl
    config_hash: 5d205bd4de80
    suite:
    - random_crowd
    commits:
    - e8039de9e958
    errors: 0
  planner=sarl:
    episodes: 500
    planned: 500
    label: sarl
    config_hash: 4586e879206d
    suite:
    - random_crowd
    commits:
    - 1a10af21e3c8
    - e8039de9e958
    errors: 0
  planner=rgl:
    episodes: 500
    planned: 500
    label: rgl
    config_hash: c600f29bf647
    suite:
    - random_crowd
    commits:
    - 1a10af21e3c8
    errors: 0
  planner=sicnav:
    episodes: 500
    planned: 500
    label: sicnav
    config_hash: 5c7c16035e35
    suite:
    - random_crowd
    commits:
    - 1a10af21e3c8
    - 47d26e347186
    - c0b41959b7bb
    errors: 0
  planner=sicnav_nonreactive:
    episodes: 500
    planned: 500
    label: sicnav (non-reactive lower level)
    config_hash: 566c7bc4877b
    suite:
    - random_crowd
    commits:
    - 47d26e347186
    errors: 0
  planner=sicnav_np:
    episodes: 500
    planned: 500
    label: sicnav_np
    config_hash: efed42a99bd4
    suite:
    - random_crowd
    commits:
    - 47d26e347186
    errors: 0
  planner=mpc_cvmm:
    episodes: 500
    planned: 500
    label: mpc_cvmm
    config_hash: 0042fc46f0c9
    suite:
    - random_crowd
    commits:
    - 47d26e347186
    errors: 0
  planner=dsrnn:
    episodes: 500
    planned: 500
    label: DS-RNN
    config_hash: fa5becef3332
    suite:
    - random_crowd
    commits:
    - 50459da1dd6c
    errors: 0
  planner=height:
    episodes: 500
    planned: 500
    label: HEIGHT
    config_hash: ebe2c0bf5e9a
    suite:
    - random_crowd
    commits:
    - d566d20178ec
    errors: 0
  planner=navistar:
    episodes: 500
    planned: 500
    label: NaviSTAR
    config_hash: 7e15378128fb
    suite:
    - random_crowd
    commits:
    - 58d78670df78
    errors: 0
sessions:
- started: '2026-12-17T19:45:35+00:00'
  commit: 47d26e347186
  machine:
    cpu: AMD EPYC
    cores: 2
    isa:
    - avx2
    python: 3.11.7
    torch: 2.13.0+cpu
    numpy: 2.4.6
  wall_time_s: 2671.7
- started: '2026-12-18T03:01:09+00:00'
  commit: bec1f99dd544
  machine:
    cpu: AMD EPYC
    cores: 2
    isa:
    - avx2
    python: 3.11.7
    torch: 2.13.0+cpu
    numpy: 2.4.6
  wall_time_s: 39.7
- started: '2026-12-18T05:01:49+00:00'
  commit: b2241eb9363b
  machine:
    cpu: AMD EPYC
    cores: 2
    isa:
    - avx2
    python: 3.11.7
    torch: 2.13.0+cpu
    numpy: 2.4.6
  wall_time_s: 32.3
- started: '2026-12-18T10:58:16+00:00'
  commit: 58d78670df78
  machine:
    cpu: AMD EPYC
    cores: 2
    isa:
    - avx2
    python: 3.11.7
    torch: 2.13.0+cpu
    numpy: 2.4.6
  wall_time_s: 34.1
  episodes_added: 500
- started: '2026-12-18T11:09:36+00:00'
  commit: 58d78670df78
  machine:
    cpu: AMD EPYC
    cores: 2
    isa:
    - avx2
    python: 3.11.7
    torch: 2.13.0+cpu
    numpy: 2.4.6
  wall_time_s: 41.4
  episodes_added: 500
- started: '2026-12-18T13:49:33+00:00'
  commit: 50459da1dd6c
  machine:
    cpu: AMD EPYC
    cores: 2
    isa:
    - avx2
    python: 3.11.7
    torch: 2.13.0+cpu
    numpy: 2.4.6
  wall_time_s: 36.4
  episodes_added: 1000
- started: '2026-12-18T14:06:18+00:00'
  commit: d566d20178ec
  machine:
    cpu: AMD EPYC
    cores: 2
    isa:
    - avx2
    python: 3.11.7
    torch: 2.13.0+cpu
    numpy: 2.4.6
  wall_time_s: 27.0
  episodes_added: 500
