artefact: eth_ucy
title: Table I's planners on the 500 recorded-crowd episodes of ETH and UCY, replayed and ORCA-seeded
command: python -m bench.release --only eth_ucy
runs:
- python -m bench.evaluate -m experiment=table1_eth_ucy hydra.sweep.dir=results/reference/eth_ucy
status: complete
episodes: 14000
planned_episodes: 14000
wall_time_s: 10194.0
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
  planner=sogudiff,suite.mode=replay:
    episodes: 500
    planned: 500
    label: sogudiff (neutral)
    config_hash: 0bdbe819a514
    suite:
    - eth_ucy
    commits:
    - 687b0af43831
    - c175f687cf3a
    errors: 0
  planner=sfm,suite.mode=replay:
    episodes: 500
    planned: 500
    label: sfm
    config_hash: b33057835512
    suite:
    - eth_ucy
    commits:
    - 687b0af43831
    - c175f687cf3a
    errors: 0
  planner=orca,suite.mode=replay:
    episodes: 500
    planned: 500
    label: orca
    config_hash: 41916f2f80b0
    suite:
    - eth_ucy
    commits:
    - 687b0af43831
    - c175f687cf3a
    errors: 0
  planner=cadrl,suite.mode=replay:
    episodes: 500
    planned: 500
    label: cadrl
    config_hash: 19eb7dcf67a7
    suite:
    - eth_ucy
    commits:
    - 687b0af43831
    - c175f687cf3a
    errors: 0
  planner=lstm_rl,suite.mode=replay:
    episodes: 500
    planned: 500
    label: lstm_rl
    config_hash: 5d205bd4de80
    suite:
    - eth_ucy
    commits:
    - 687b0af43831
    - c175f687cf3a
    errors: 0
  planner=sarl,suite.mode=replay:
    episodes: 500
    planned: 500
    label: sarl
    config_hash: 4586e879206d
    suite:
    - eth_ucy
    commits:
    - 687b0af43831
    - c175f687cf3a
    errors: 0
  planner=rgl,suite.mode=replay:
    episodes: 500
    planned: 500
    label: rgl
    config_hash: c600f29bf647
    suite:
    - eth_ucy
    commits:
    - 687b0af43831
    - c175f687cf3a
    errors: 0
  planner=sicnav,suite.mode=replay:
    episodes: 500
    planned: 500
    label: sicnav
    config_hash: 5c7c16035e35
    suite:
    - eth_ucy
    commits:
    - 3059bc34ce3f
    - 687b0af43831
    - c175f687cf3a
    - c7537319e33b
    errors: 0
  planner=sicnav_nonreactive,suite.mode=replay:
    episodes: 500
    planned: 500
    label: sicnav (non-reactive lower level)
    config_hash: 566c7bc4877b
    suite:
    - eth_ucy
    commits:
    - 687b0af43831
    - c7537319e33b
    errors: 0
  planner=sicnav_np,suite.mode=replay:
    episodes: 500
    planned: 500
    label: sicnav_np
    config_hash: efed42a99bd4
    suite:
    - eth_ucy
    commits:
    - 687b0af43831
    - c7537319e33b
    errors: 0
  planner=mpc_cvmm,suite.mode=replay:
    episodes: 500
    planned: 500
    label: mpc_cvmm
    config_hash: 0042fc46f0c9
    suite:
    - eth_ucy
    commits:
    - 687b0af43831
    errors: 0
  planner=dsrnn,suite.mode=replay:
    episodes: 500
    planned: 500
    label: DS-RNN
    config_hash: fa5becef3332
    suite:
    - eth_ucy
    commits:
    - 50459da1dd6c
    errors: 0
  planner=height,suite.mode=replay:
    episodes: 500
    planned: 500
    label: HEIGHT
    config_hash: ebe2c0bf5e9a
    suite:
    - eth_ucy
    commits:
    - d566d20178ec
    errors: 0
  planner=navistar,suite.mode=replay:
    episodes: 500
    planned: 500
    label: NaviSTAR
    config_hash: 7e15378128fb
    suite:
    - eth_ucy
    commits:
    - 58d78670df78
    errors: 0
  planner=sogudiff,suite.mode=orca_seeded:
    episodes: 500
    planned: 500
    label: sogudiff (neutral)
    config_hash: 0bdbe819a514
    suite:
    - eth_ucy_orca
    commits:
    - 687b0af43831
    errors: 0
  planner=sfm,suite.mode=orca_seeded:
    episodes: 500
    planned: 500
    label: sfm
    config_hash: b33057835512
    suite:
    - eth_ucy_orca
    commits:
    - 687b0af43831
    errors: 0
  planner=orca,suite.mode=orca_seeded:
    episodes: 500
    planned: 500
    label: orca
    config_hash: 41916f2f80b0
    suite:
    - eth_ucy_orca
    commits:
    - 687b0af43831
    errors: 0
  planner=cadrl,suite.mode=orca_seeded:
    episodes: 500
    planned: 500
    label: cadrl
    config_hash: 19eb7dcf67a7
    suite:
    - eth_ucy_orca
    commits:
    - 687b0af43831
    errors: 0
  planner=lstm_rl,suite.mode=orca_seeded:
    episodes: 500
    planned: 500
    label: lstm_rl
    config_hash: 5d205bd4de80
    suite:
    - eth_ucy_orca
    commits:
    - 687b0af43831
    errors: 0
  planner=sarl,suite.mode=orca_seeded:
    episodes: 500
    planned: 500
    label: sarl
    config_hash: 4586e879206d
    suite:
    - eth_ucy_orca
    commits:
    - 687b0af43831
    errors: 0
  planner=rgl,suite.mode=orca_seeded:
    episodes: 500
    planned: 500
    label: rgl
    config_hash: c600f29bf647
    suite:
    - eth_ucy_orca
    commits:
    - 687b0af43831
    errors: 0
  planner=sicnav,suite.mode=orca_seeded:
    episodes: 500
    planned: 500
    label: sicnav
    config_hash: 5c7c16035e35
    suite:
    - eth_ucy_orca
    commits:
    - 687b0af43831
    errors: 0
  planner=sicnav_nonreactive,suite.mode=orca_seeded:
    episodes: 500
    planned: 500
    label: sicnav (non-reactive lower level)
    config_hash: 566c7bc4877b
    suite:
    - eth_ucy_orca
    commits:
    - 687b0af43831
    errors: 0
  planner=sicnav_np,suite.mode=orca_seeded:
    episodes: 500
    planned: 500
    label: sicnav_np
    config_hash: efed42a99bd4
    suite:
    - eth_ucy_orca
    commits:
    - 687b0af43831
    errors: 0
  planner=mpc_cvmm,suite.mode=orca_seeded:
    episodes: 500
    planned: 500
    label: mpc_cvmm
    config_hash: 0042fc46f0c9
    suite:
    - eth_ucy_orca
    commits:
    - 687b0af43831
    errors: 0
  planner=dsrnn,suite.mode=orca_seeded:
    episodes: 500
    planned: 500
    label: DS-RNN
    config_hash: fa5becef3332
    suite:
    - eth_ucy_orca
    commits:
    - 50459da1dd6c
    errors: 0
  planner=height,suite.mode=orca_seeded:
    episodes: 500
    planned: 500
    label: HEIGHT
    config_hash: ebe2c0bf5e9a
    suite:
    - eth_ucy_orca
    commits:
    - d566d20178ec
    errors: 0
  planner=navistar,suite.mode=orca_seeded:
    episodes: 500
    planned: 500
    label: NaviSTAR
    config_hash: 7e15378128fb
    suite:
    - eth_ucy_orca
    commits:
    - 58d78670df78
    errors: 0
sessions:
- started: '2026-12-18T00:07:12+00:00'
  commit: c175f687cf3a
  machine:
    cpu: AMD EPYC
    cores: 2
    isa:
    - avx2
    python: 3.11.7
    torch: 2.13.0+cpu
    numpy: 2.4.6
  wall_time_s: 2140.6
  failed: true
- started: '2026-12-18T01:19:01+00:00'
  commit: c7537319e33b
  machine:
    cpu: AMD EPYC
    cores: 2
    isa:
    - avx2
    python: 3.11.7
    torch: 2.13.0+cpu
    numpy: 2.4.6
  wall_time_s: 1269.5
  failed: true
- started: '2026-12-18T01:40:29+00:00'
  commit: 687b0af43831
  machine:
    cpu: AMD EPYC
    cores: 2
    isa:
    - avx2
    python: 3.11.7
    torch: 2.13.0+cpu
    numpy: 2.4.6
  wall_time_s: 6408.1
- started: '2026-12-18T03:41:59+00:00'
  commit: faa445f36e19
  machine:
    cpu: AMD EPYC
    cores: 2
    isa:
    - avx2
    python: 3.11.7
    torch: 2.13.0+cpu
    numpy: 2.4.6
  wall_time_s: 69.6
- started: '2026-12-18T05:02:41+00:00'
  commit: b2241eb9363b
  machine:
    cpu: AMD EPYC
    cores: 2
    isa:
    - avx2
    python: 3.11.7
    torch: 2.13.0+cpu
    numpy: 2.4.6
  wall_time_s: 56.0
- started: '2026-12-18T10:59:11+00:00'
  commit: 58d78670df78
  machine:
    cpu: AMD EPYC
    cores: 2
    isa:
    - avx2
    python: 3.11.7
    torch: 2.13.0+cpu
    numpy: 2.4.6
  wall_time_s: 56.4
  episodes_added: 1000
- started: '2026-12-18T11:10:48+00:00'
  commit: 58d78670df78
  machine:
    cpu: AMD EPYC
    cores: 2
    isa:
    - avx2
    python: 3.11.7
    torch: 2.13.0+cpu
    numpy: 2.4.6
  wall_time_s: 87.0
  episodes_added: 1000
- started: '2026-12-18T13:53:04+00:00'
  commit: 50459da1dd6c
  machine:
    cpu: AMD EPYC
    cores: 2
    isa:
    - avx2
    python: 3.11.7
    torch: 2.13.0+cpu
    numpy: 2.4.6
  wall_time_s: 64.4
  episodes_added: 2000
- started: '2026-12-18T14:06:56+00:00'
  commit: d566d20178ec
  machine:
    cpu: AMD EPYC
    cores: 2
    isa:
    - avx2
    python: 3.11.7
    torch: 2.13.0+cpu
    numpy: 2.4.6
  wall_time_s: 42.4
  episodes_added: 1000
