artefact: table2_gated
title: 'Table II with the style gate (planner=sogudiff_gated): the same sweep, the same 500 geometric scenes'
command: python -m bench.release --only table2_gated
runs:
- python -m bench.evaluate -m experiment=table2_single_axis suite=geometric planner=sogudiff_gated planner.threads=1 hydra/launcher=joblib
  hydra.sweep.dir=results/reference/table2_gated
status: complete
episodes: 8500
planned_episodes: 8500
wall_time_s: 4670.4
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
  planner.style={prox:0,pass:0,yield:0,group:0},planner.threads=1,planner=sogudiff_gated,suite=geometric:
    episodes: 500
    planned: 500
    label: sogudiff (neutral)
    config_hash: ff631b2e97d1
    suite:
    - geometric
    commits:
    - 7bb5213fab5f
    errors: 0
  planner.style={prox:-1,pass:0,yield:0,group:0},planner.threads=1,planner=sogudiff_gated,suite=geometric:
    episodes: 500
    planned: 500
    label: sogudiff (prox=-1)
    config_hash: 4b3a6fb39c1b
    suite:
    - geometric
    commits:
    - 7bb5213fab5f
    errors: 0
  planner.style={prox:-0.5,pass:0,yield:0,group:0},planner.threads=1,planner=sogudiff_gated,suite=geometric:
    episodes: 500
    planned: 500
    label: sogudiff (prox=-0.5)
    config_hash: f4e3bfd4caad
    suite:
    - geometric
    commits:
    - 8fc58a47175f
    errors: 0
  planner.style={prox:0.5,pass:0,yield:0,group:0},planner.threads=1,planner=sogudiff_gated,suite=geometric:
    episodes: 500
    planned: 500
    label: sogudiff (prox=+0.5)
    config_hash: 8e72b38b089c
    suite:
    - geometric
    commits:
    - 3331621d6010
    errors: 0
  planner.style={prox:1,pass:0,yield:0,group:0},planner.threads=1,planner=sogudiff_gated,suite=geometric:
    episodes: 500
    planned: 500
    label: sogudiff (prox=+1)
    config_hash: 6eeaa6ff1f49
    suite:
    - geometric
    commits:
    - 3331621d6010
    errors: 0
  planner.style={prox:0,pass:-1,yield:0,group:0},planner.threads=1,planner=sogudiff_gated,suite=geometric:
    episodes: 500
    planned: 500
    label: sogudiff (pass=-1)
    config_hash: 58efc17002b0
    suite:
    - geometric
    commits:
    - 3331621d6010
    errors: 0
  planner.style={prox:0,pass:-0.5,yield:0,group:0},planner.threads=1,planner=sogudiff_gated,suite=geometric:
    episodes: 500
    planned: 500
    label: sogudiff (pass=-0.5)
    config_hash: 90c925bc5f79
    suite:
    - geometric
    commits:
    - 3331621d6010
    errors: 0
  planner.style={prox:0,pass:0.5,yield:0,group:0},planner.threads=1,planner=sogudiff_gated,suite=geometric:
    episodes: 500
    planned: 500
    label: sogudiff (pass=+0.5)
    config_hash: a7ecd770b01a
    suite:
    - geometric
    commits:
    - 3331621d6010
    errors: 0
  planner.style={prox:0,pass:1,yield:0,group:0},planner.threads=1,planner=sogudiff_gated,suite=geometric:
    episodes: 500
    planned: 500
    label: sogudiff (pass=+1)
    config_hash: eddf77082b6c
    suite:
    - geometric
    commits:
    - 3331621d6010
    errors: 0
  planner.style={prox:0,pass:0,yield:-1,group:0},planner.threads=1,planner=sogudiff_gated,suite=geometric:
    episodes: 500
    planned: 500
    label: sogudiff (yield=-1)
    config_hash: e664632031ec
    suite:
    - geometric
    commits:
    - 8fc58a47175f
    errors: 0
  planner.style={prox:0,pass:0,yield:-0.5,group:0},planner.threads=1,planner=sogudiff_gated,suite=geometric:
    episodes: 500
    planned: 500
    label: sogudiff (yield=-0.5)
    config_hash: 505e61bb3002
    suite:
    - geometric
    commits:
    - 8fc58a47175f
    errors: 0
  planner.style={prox:0,pass:0,yield:0.5,group:0},planner.threads=1,planner=sogudiff_gated,suite=geometric:
    episodes: 500
    planned: 500
    label: sogudiff (yield=+0.5)
    config_hash: 2a58d7c94295
    suite:
    - geometric
    commits:
    - 8fc58a47175f
    errors: 0
  planner.style={prox:0,pass:0,yield:1,group:0},planner.threads=1,planner=sogudiff_gated,suite=geometric:
    episodes: 500
    planned: 500
    label: sogudiff (yield=+1)
    config_hash: 30ff7f71f52e
    suite:
    - geometric
    commits:
    - 8fc58a47175f
    errors: 0
  planner.style={prox:0,pass:0,yield:0,group:-1},planner.threads=1,planner=sogudiff_gated,suite=geometric:
    episodes: 500
    planned: 500
    label: sogudiff (group=-1)
    config_hash: a3f51b265d48
    suite:
    - geometric
    commits:
    - 8fc58a47175f
    errors: 0
  planner.style={prox:0,pass:0,yield:0,group:-0.5},planner.threads=1,planner=sogudiff_gated,suite=geometric:
    episodes: 500
    planned: 500
    label: sogudiff (group=-0.5)
    config_hash: 76962ed978e9
    suite:
    - geometric
    commits:
    - 8fc58a47175f
    errors: 0
  planner.style={prox:0,pass:0,yield:0,group:0.5},planner.threads=1,planner=sogudiff_gated,suite=geometric:
    episodes: 500
    planned: 500
    label: sogudiff (group=+0.5)
    config_hash: f894e337c2ae
    suite:
    - geometric
    commits:
    - 8fc58a47175f
    errors: 0
  planner.style={prox:0,pass:0,yield:0,group:1},planner.threads=1,planner=sogudiff_gated,suite=geometric:
    episodes: 500
    planned: 500
    label: sogudiff (group=+1)
    config_hash: e7c228b8f3ed
    suite:
    - geometric
    commits:
    - 8fc58a47175f
    errors: 0
sessions:
- started: '2026-12-18T17:44:14+00:00'
  commit: 7bb5213fab5f
  machine:
    cpu: AMD EPYC
    cores: 2
    isa:
    - avx2
    python: 3.11.7
    torch: 2.13.0+cpu
    numpy: 2.4.6
  wall_time_s: 4670.4
  episodes_added: 5500
