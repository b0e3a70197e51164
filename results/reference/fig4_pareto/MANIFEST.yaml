artefact: fig4_pareto
title: 'Fig. 4: TTG vs PSI on random_crowd, SoGuDiff''s prox axis against the baselines of Table I'
command: python -m bench.release --only fig4_pareto
runs:
- python -m bench.evaluate -m planner=sogudiff suite=random_crowd planner.style.prox=-1.0,-0.75,-0.5,-0.25,0.25,0.5,0.75,1.0
  hydra.sweep.dir=results/reference/fig4_pareto
status: complete
episodes: 4000
planned_episodes: 4000
wall_time_s: 9441.1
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
pool_with:
- table1
jobs:
  planner.style.prox=-1.0,planner=sogudiff,suite=random_crowd:
    episodes: 500
    planned: 500
    label: sogudiff (prox=-1)
    config_hash: ce183f035528
    suite:
    - random_crowd
    commits:
    - 687b0af43831
    errors: 0
  planner.style.prox=-0.75,planner=sogudiff,suite=random_crowd:
    episodes: 500
    planned: 500
    label: sogudiff (prox=-0.75)
    config_hash: aa5887b0daf7
    suite:
    - random_crowd
    commits:
    - 687b0af43831
    errors: 0
  planner.style.prox=-0.5,planner=sogudiff,suite=random_crowd:
    episodes: 500
    planned: 500
    label: sogudiff (prox=-0.5)
    config_hash: f8a968283894
    suite:
    - random_crowd
    commits:
    - 687b0af43831
    errors: 0
  planner.style.prox=-0.25,planner=sogudiff,suite=random_crowd:
    episodes: 500
    planned: 500
    label: sogudiff (prox=-0.25)
    config_hash: 7b539ad32475
    suite:
    - random_crowd
    commits:
    - 687b0af43831
    errors: 0
  planner.style.prox=0.25,planner=sogudiff,suite=random_crowd:
    episodes: 500
    planned: 500
    label: sogudiff (prox=+0.25)
    config_hash: f4f66abb5b2e
    suite:
    - random_crowd
    commits:
    - 687b0af43831
    errors: 0
  planner.style.prox=0.5,planner=sogudiff,suite=random_crowd:
    episodes: 500
    planned: 500
    label: sogudiff (prox=+0.5)
    config_hash: 4840918c089a
    suite:
    - random_crowd
    commits:
    - 687b0af43831
    errors: 0
  planner.style.prox=0.75,planner=sogudiff,suite=random_crowd:
    episodes: 500
    planned: 500
    label: sogudiff (prox=+0.75)
    config_hash: 82025b1aa07f
    suite:
    - random_crowd
    commits:
    - 687b0af43831
    errors: 0
  planner.style.prox=1.0,planner=sogudiff,suite=random_crowd:
    episodes: 500
    planned: 500
    label: sogudiff (prox=+1)
    config_hash: 33f7628a3aa1
    suite:
    - random_crowd
    commits:
    - 687b0af43831
    errors: 0
sessions:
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
  wall_time_s: 4027.5
  episodes_added: 2000
- started: '2026-12-18T08:24:47+00:00'
  commit: 687b0af43831
  machine:
    cpu: AMD EPYC
    cores: 2
    isa:
    - avx2
    python: 3.11.7
    torch: 2.13.0+cpu
    numpy: 2.4.6
  wall_time_s: 966.9
  episodes_added: 500
- started: '2026-12-18T07:37:52+00:00'
  commit: 687b0af43831
  machine:
    cpu: AMD EPYC
    cores: 2
    isa:
    - avx2
    python: 3.11.7
    torch: 2.13.0+cpu
    numpy: 2.4.6
  wall_time_s: 4446.7
  failed: true
  episodes_added: 1500
