artefact: table2
title: 'Table II: each style axis at -1, -0.5, +0.5, +1 and neutral on the 500 geometric scenes'
command: python -m bench.release --only table2
runs:
- python -m bench.evaluate -m experiment=table2_single_axis suite=geometric hydra.sweep.dir=results/reference/table2
status: complete
episodes: 8500
planned_episodes: 8500
wall_time_s: 20854.3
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
  planner.style={prox:0,pass:0,yield:0,group:0},suite=geometric:
    episodes: 500
    planned: 500
    label: sogudiff (neutral)
    config_hash: e1f721551106
    suite:
    - geometric
    commits:
    - 47d26e347186
    errors: 0
  planner.style={prox:-1,pass:0,yield:0,group:0},suite=geometric:
    episodes: 500
    planned: 500
    label: sogudiff (prox=-1)
    config_hash: 87f12c19c0d4
    suite:
    - geometric
    commits:
    - 47d26e347186
    errors: 0
  planner.style={prox:-0.5,pass:0,yield:0,group:0},suite=geometric:
    episodes: 500
    planned: 500
    label: sogudiff (prox=-0.5)
    config_hash: 6ddc7dc5a021
    suite:
    - geometric
    commits:
    - 47d26e347186
    - efdd1b6a5d98
    errors: 0
  planner.style={prox:0.5,pass:0,yield:0,group:0},suite=geometric:
    episodes: 500
    planned: 500
    label: sogudiff (prox=+0.5)
    config_hash: 8b24b6d3558e
    suite:
    - geometric
    commits:
    - efdd1b6a5d98
    errors: 0
  planner.style={prox:1,pass:0,yield:0,group:0},suite=geometric:
    episodes: 500
    planned: 500
    label: sogudiff (prox=+1)
    config_hash: 391f014e0528
    suite:
    - geometric
    commits:
    - c175f687cf3a
    - efdd1b6a5d98
    errors: 0
  planner.style={prox:0,pass:-1,yield:0,group:0},suite=geometric:
    episodes: 500
    planned: 500
    label: sogudiff (pass=-1)
    config_hash: 49b362941678
    suite:
    - geometric
    commits:
    - 3059bc34ce3f
    - c175f687cf3a
    - c7537319e33b
    errors: 0
  planner.style={prox:0,pass:-0.5,yield:0,group:0},suite=geometric:
    episodes: 500
    planned: 500
    label: sogudiff (pass=-0.5)
    config_hash: e60fe19462ac
    suite:
    - geometric
    commits:
    - c7537319e33b
    errors: 0
  planner.style={prox:0,pass:0.5,yield:0,group:0},suite=geometric:
    episodes: 500
    planned: 500
    label: sogudiff (pass=+0.5)
    config_hash: 30b15acc555d
    suite:
    - geometric
    commits:
    - 687b0af43831
    errors: 0
  planner.style={prox:0,pass:1,yield:0,group:0},suite=geometric:
    episodes: 500
    planned: 500
    label: sogudiff (pass=+1)
    config_hash: 6ea5ed000fbc
    suite:
    - geometric
    commits:
    - 687b0af43831
    errors: 0
  planner.style={prox:0,pass:0,yield:-1,group:0},suite=geometric:
    episodes: 500
    planned: 500
    label: sogudiff (yield=-1)
    config_hash: 6c08e56a270b
    suite:
    - geometric
    commits:
    - 687b0af43831
    errors: 0
  planner.style={prox:0,pass:0,yield:-0.5,group:0},suite=geometric:
    episodes: 500
    planned: 500
    label: sogudiff (yield=-0.5)
    config_hash: e31617ca3aa5
    suite:
    - geometric
    commits:
    - 687b0af43831
    errors: 0
  planner.style={prox:0,pass:0,yield:0.5,group:0},suite=geometric:
    episodes: 500
    planned: 500
    label: sogudiff (yield=+0.5)
    config_hash: a13cb294c2ad
    suite:
    - geometric
    commits:
    - 687b0af43831
    errors: 0
  planner.style={prox:0,pass:0,yield:1,group:0},suite=geometric:
    episodes: 500
    planned: 500
    label: sogudiff (yield=+1)
    config_hash: b99db8cba17e
    suite:
    - geometric
    commits:
    - 687b0af43831
    errors: 0
  planner.style={prox:0,pass:0,yield:0,group:-1},suite=geometric:
    episodes: 500
    planned: 500
    label: sogudiff (group=-1)
    config_hash: b337e6b74487
    suite:
    - geometric
    commits:
    - 687b0af43831
    errors: 0
  planner.style={prox:0,pass:0,yield:0,group:-0.5},suite=geometric:
    episodes: 500
    planned: 500
    label: sogudiff (group=-0.5)
    config_hash: ef0728cb9b8d
    suite:
    - geometric
    commits:
    - 687b0af43831
    errors: 0
  planner.style={prox:0,pass:0,yield:0,group:0.5},suite=geometric:
    episodes: 500
    planned: 500
    label: sogudiff (group=+0.5)
    config_hash: d91d3a80aba9
    suite:
    - geometric
    commits:
    - 687b0af43831
    errors: 0
  planner.style={prox:0,pass:0,yield:0,group:1},suite=geometric:
    episodes: 500
    planned: 500
    label: sogudiff (group=+1)
    config_hash: 75bcd6b0e036
    suite:
    - geometric
    commits:
    - 687b0af43831
    errors: 0
sessions:
- started: '2026-12-18T00:02:05+00:00'
  commit: c175f687cf3a
  machine:
    cpu: AMD EPYC
    cores: 2
    isa:
    - avx2
    python: 3.11.7
    torch: 2.13.0+cpu
    numpy: 2.4.6
  wall_time_s: 2447.7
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
  wall_time_s: 7979.2
  failed: true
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
  wall_time_s: 861.3
  failed: true
- started: '2026-12-18T04:14:27+00:00'
  commit: 687b0af43831
  machine:
    cpu: AMD EPYC
    cores: 2
    isa:
    - avx2
    python: 3.11.7
    torch: 2.13.0+cpu
    numpy: 2.4.6
  wall_time_s: 9566.1
