artefact: table3
title: 'Table III: the six composed styles on the 500 geometric scenes'
command: python -m bench.release --only table3
runs:
- python -m bench.evaluate -m experiment=table3_composition suite=geometric hydra.sweep.dir=results/reference/table3
status: complete
episodes: 3000
planned_episodes: 3000
wall_time_s: 5850.5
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
  planner.style={prox:-1,pass:0,yield:0,group:1},suite=geometric:
    episodes: 500
    planned: 500
    label: sogudiff (prox=-1, group=+1)
    config_hash: 0640a8388b1d
    suite:
    - geometric
    commits:
    - efdd1b6a5d98
    errors: 0
  planner.style={prox:0,pass:1,yield:1,group:0},suite=geometric:
    episodes: 500
    planned: 500
    label: sogudiff (pass=+1, yield=+1)
    config_hash: caeb517b0a99
    suite:
    - geometric
    commits:
    - c175f687cf3a
    - efdd1b6a5d98
    errors: 0
  planner.style={prox:1,pass:-1,yield:-1,group:0},suite=geometric:
    episodes: 500
    planned: 500
    label: sogudiff (prox=+1, pass=-1, yield=-1)
    config_hash: 54bd94bed93b
    suite:
    - geometric
    commits:
    - c175f687cf3a
    errors: 0
  planner.style={prox:0,pass:-1,yield:1,group:-1},suite=geometric:
    episodes: 500
    planned: 500
    label: sogudiff (pass=-1, yield=+1, group=-1)
    config_hash: 618fe2832881
    suite:
    - geometric
    commits:
    - 3059bc34ce3f
    - c175f687cf3a
    - c7537319e33b
    errors: 0
  planner.style={prox:1,pass:1,yield:1,group:1},suite=geometric:
    episodes: 500
    planned: 500
    label: sogudiff (prox=+1, pass=+1, yield=+1, group=+1)
    config_hash: a1694ec0f75c
    suite:
    - geometric
    commits:
    - c7537319e33b
    errors: 0
  planner.style={prox:-1,pass:-1,yield:-1,group:-1},suite=geometric:
    episodes: 500
    planned: 500
    label: sogudiff (prox=-1, pass=-1, yield=-1, group=-1)
    config_hash: 9768e6dd6282
    suite:
    - geometric
    commits:
    - c7537319e33b
    errors: 0
sessions:
- started: '2026-12-18T00:02:06+00:00'
  commit: c175f687cf3a
  machine:
    cpu: AMD EPYC
    cores: 2
    isa:
    - avx2
    python: 3.11.7
    torch: 2.13.0+cpu
    numpy: 2.4.6
  wall_time_s: 2446.6
  failed: true
- started: '2026-12-18T01:15:53+00:00'
  commit: c7537319e33b
  machine:
    cpu: AMD EPYC
    cores: 2
    isa:
    - avx2
    python: 3.11.7
    torch: 2.13.0+cpu
    numpy: 2.4.6
  wall_time_s: 3403.9
