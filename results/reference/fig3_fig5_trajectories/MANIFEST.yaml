artefact: fig3_fig5_trajectories
title: 'Fig. 3 and Fig. 5: closed-loop trajectories over 10 seeds on four geometric scenes'
command: python -m bench.release --only fig3_fig5_trajectories
runs:
- python -m bench.evaluate -m experiment=fig_sweep hydra.sweep.dir=results/reference/fig3_fig5_trajectories/fig5_sweep
- python -m bench.evaluate -m experiment=fig_compose hydra.sweep.dir=results/reference/fig3_fig5_trajectories/fig3_compose
status: complete
episodes: 960
planned_episodes: 960
wall_time_s: 2431.3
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
  fig5_sweep/planner.style={prox:0,pass:0,yield:0,group:0},run.seed=0:
    episodes: 4
    planned: 4
    label: sogudiff (neutral)
    config_hash: e1f721551106
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig5_sweep/planner.style={prox:-1,pass:0,yield:0,group:0},run.seed=0:
    episodes: 4
    planned: 4
    label: sogudiff (prox=-1)
    config_hash: 87f12c19c0d4
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig5_sweep/planner.style={prox:-0.5,pass:0,yield:0,group:0},run.seed=0:
    episodes: 4
    planned: 4
    label: sogudiff (prox=-0.5)
    config_hash: 6ddc7dc5a021
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig5_sweep/planner.style={prox:0.5,pass:0,yield:0,group:0},run.seed=0:
    episodes: 4
    planned: 4
    label: sogudiff (prox=+0.5)
    config_hash: 8b24b6d3558e
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig5_sweep/planner.style={prox:1,pass:0,yield:0,group:0},run.seed=0:
    episodes: 4
    planned: 4
    label: sogudiff (prox=+1)
    config_hash: 391f014e0528
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig5_sweep/planner.style={prox:0,pass:-1,yield:0,group:0},run.seed=0:
    episodes: 4
    planned: 4
    label: sogudiff (pass=-1)
    config_hash: 49b362941678
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig5_sweep/planner.style={prox:0,pass:-0.5,yield:0,group:0},run.seed=0:
    episodes: 4
    planned: 4
    label: sogudiff (pass=-0.5)
    config_hash: e60fe19462ac
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig5_sweep/planner.style={prox:0,pass:0.5,yield:0,group:0},run.seed=0:
    episodes: 4
    planned: 4
    label: sogudiff (pass=+0.5)
    config_hash: 30b15acc555d
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig5_sweep/planner.style={prox:0,pass:1,yield:0,group:0},run.seed=0:
    episodes: 4
    planned: 4
    label: sogudiff (pass=+1)
    config_hash: 6ea5ed000fbc
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig5_sweep/planner.style={prox:0,pass:0,yield:-1,group:0},run.seed=0:
    episodes: 4
    planned: 4
    label: sogudiff (yield=-1)
    config_hash: 6c08e56a270b
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig5_sweep/planner.style={prox:0,pass:0,yield:-0.5,group:0},run.seed=0:
    episodes: 4
    planned: 4
    label: sogudiff (yield=-0.5)
    config_hash: e31617ca3aa5
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig5_sweep/planner.style={prox:0,pass:0,yield:0.5,group:0},run.seed=0:
    episodes: 4
    planned: 4
    label: sogudiff (yield=+0.5)
    config_hash: a13cb294c2ad
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig5_sweep/planner.style={prox:0,pass:0,yield:1,group:0},run.seed=0:
    episodes: 4
    planned: 4
    label: sogudiff (yield=+1)
    config_hash: b99db8cba17e
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig5_sweep/planner.style={prox:0,pass:0,yield:0,group:-1},run.seed=0:
    episodes: 4
    planned: 4
    label: sogudiff (group=-1)
    config_hash: b337e6b74487
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig5_sweep/planner.style={prox:0,pass:0,yield:0,group:-0.5},run.seed=0:
    episodes: 4
    planned: 4
    label: sogudiff (group=-0.5)
    config_hash: ef0728cb9b8d
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig5_sweep/planner.style={prox:0,pass:0,yield:0,group:0.5},run.seed=0:
    episodes: 4
    planned: 4
    label: sogudiff (group=+0.5)
    config_hash: d91d3a80aba9
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig5_sweep/planner.style={prox:0,pass:0,yield:0,group:1},run.seed=0:
    episodes: 4
    planned: 4
    label: sogudiff (group=+1)
    config_hash: 75bcd6b0e036
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig5_sweep/planner.style={prox:0,pass:0,yield:0,group:0},run.seed=1:
    episodes: 4
    planned: 4
    label: sogudiff (neutral)
    config_hash: b337ac874767
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig5_sweep/planner.style={prox:-1,pass:0,yield:0,group:0},run.seed=1:
    episodes: 4
    planned: 4
    label: sogudiff (prox=-1)
    config_hash: c1d66e6366c1
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig5_sweep/planner.style={prox:-0.5,pass:0,yield:0,group:0},run.seed=1:
    episodes: 4
    planned: 4
    label: sogudiff (prox=-0.5)
    config_hash: 66bddc568933
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig5_sweep/planner.style={prox:0.5,pass:0,yield:0,group:0},run.seed=1:
    episodes: 4
    planned: 4
    label: sogudiff (prox=+0.5)
    config_hash: 02a8d0113bcb
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig5_sweep/planner.style={prox:1,pass:0,yield:0,group:0},run.seed=1:
    episodes: 4
    planned: 4
    label: sogudiff (prox=+1)
    config_hash: 7278991be6b7
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig5_sweep/planner.style={prox:0,pass:-1,yield:0,group:0},run.seed=1:
    episodes: 4
    planned: 4
    label: sogudiff (pass=-1)
    config_hash: ecba0306b9e2
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig5_sweep/planner.style={prox:0,pass:-0.5,yield:0,group:0},run.seed=1:
    episodes: 4
    planned: 4
    label: sogudiff (pass=-0.5)
    config_hash: b2328fe381c9
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig5_sweep/planner.style={prox:0,pass:0.5,yield:0,group:0},run.seed=1:
    episodes: 4
    planned: 4
    label: sogudiff (pass=+0.5)
    config_hash: 31f7dce6ab2c
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig5_sweep/planner.style={prox:0,pass:1,yield:0,group:0},run.seed=1:
    episodes: 4
    planned: 4
    label: sogudiff (pass=+1)
    config_hash: 87c1897c0301
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig5_sweep/planner.style={prox:0,pass:0,yield:-1,group:0},run.seed=1:
    episodes: 4
    planned: 4
    label: sogudiff (yield=-1)
    config_hash: df1c56615699
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig5_sweep/planner.style={prox:0,pass:0,yield:-0.5,group:0},run.seed=1:
    episodes: 4
    planned: 4
    label: sogudiff (yield=-0.5)
    config_hash: 3731b6c22029
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig5_sweep/planner.style={prox:0,pass:0,yield:0.5,group:0},run.seed=1:
    episodes: 4
    planned: 4
    label: sogudiff (yield=+0.5)
    config_hash: bd2b7ec03dce
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig5_sweep/planner.style={prox:0,pass:0,yield:1,group:0},run.seed=1:
    episodes: 4
    planned: 4
    label: sogudiff (yield=+1)
    config_hash: 818980ed4baa
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig5_sweep/planner.style={prox:0,pass:0,yield:0,group:-1},run.seed=1:
    episodes: 4
    planned: 4
    label: sogudiff (group=-1)
    config_hash: 844872a6ea68
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig5_sweep/planner.style={prox:0,pass:0,yield:0,group:-0.5},run.seed=1:
    episodes: 4
    planned: 4
    label: sogudiff (group=-0.5)
    config_hash: 441b3071298f
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig5_sweep/planner.style={prox:0,pass:0,yield:0,group:0.5},run.seed=1:
    episodes: 4
    planned: 4
    label: sogudiff (group=+0.5)
    config_hash: ca89dec7f869
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig5_sweep/planner.style={prox:0,pass:0,yield:0,group:1},run.seed=1:
    episodes: 4
    planned: 4
    label: sogudiff (group=+1)
    config_hash: ac88db8e7697
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig5_sweep/planner.style={prox:0,pass:0,yield:0,group:0},run.seed=2:
    episodes: 4
    planned: 4
    label: sogudiff (neutral)
    config_hash: 0318f3b3db23
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig5_sweep/planner.style={prox:-1,pass:0,yield:0,group:0},run.seed=2:
    episodes: 4
    planned: 4
    label: sogudiff (prox=-1)
    config_hash: 5169e8aa13a4
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig5_sweep/planner.style={prox:-0.5,pass:0,yield:0,group:0},run.seed=2:
    episodes: 4
    planned: 4
    label: sogudiff (prox=-0.5)
    config_hash: 5407d6aee6f3
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig5_sweep/planner.style={prox:0.5,pass:0,yield:0,group:0},run.seed=2:
    episodes: 4
    planned: 4
    label: sogudiff (prox=+0.5)
    config_hash: 8e494c0962eb
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig5_sweep/planner.style={prox:1,pass:0,yield:0,group:0},run.seed=2:
    episodes: 4
    planned: 4
    label: sogudiff (prox=+1)
    config_hash: 525e6ccb804b
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig5_sweep/planner.style={prox:0,pass:-1,yield:0,group:0},run.seed=2:
    episodes: 4
    planned: 4
    label: sogudiff (pass=-1)
    config_hash: 714d2ffa8767
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig5_sweep/planner.style={prox:0,pass:-0.5,yield:0,group:0},run.seed=2:
    episodes: 4
    planned: 4
    label: sogudiff (pass=-0.5)
    config_hash: b1cb5601816a
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig5_sweep/planner.style={prox:0,pass:0.5,yield:0,group:0},run.seed=2:
    episodes: 4
    planned: 4
    label: sogudiff (pass=+0.5)
    config_hash: dfc2b514fd1a
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig5_sweep/planner.style={prox:0,pass:1,yield:0,group:0},run.seed=2:
    episodes: 4
    planned: 4
    label: sogudiff (pass=+1)
    config_hash: 98b7b32b6e27
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig5_sweep/planner.style={prox:0,pass:0,yield:-1,group:0},run.seed=2:
    episodes: 4
    planned: 4
    label: sogudiff (yield=-1)
    config_hash: 46bba411cf45
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig5_sweep/planner.style={prox:0,pass:0,yield:-0.5,group:0},run.seed=2:
    episodes: 4
    planned: 4
    label: sogudiff (yield=-0.5)
    config_hash: 2e8ea9afb8ad
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig5_sweep/planner.style={prox:0,pass:0,yield:0.5,group:0},run.seed=2:
    episodes: 4
    planned: 4
    label: sogudiff (yield=+0.5)
    config_hash: 4ac028a963a7
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig5_sweep/planner.style={prox:0,pass:0,yield:1,group:0},run.seed=2:
    episodes: 4
    planned: 4
    label: sogudiff (yield=+1)
    config_hash: aa562861a27f
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig5_sweep/planner.style={prox:0,pass:0,yield:0,group:-1},run.seed=2:
    episodes: 4
    planned: 4
    label: sogudiff (group=-1)
    config_hash: d1b43cc9647a
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig5_sweep/planner.style={prox:0,pass:0,yield:0,group:-0.5},run.seed=2:
    episodes: 4
    planned: 4
    label: sogudiff (group=-0.5)
    config_hash: 63a07bba2d48
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig5_sweep/planner.style={prox:0,pass:0,yield:0,group:0.5},run.seed=2:
    episodes: 4
    planned: 4
    label: sogudiff (group=+0.5)
    config_hash: 51071b1da94d
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig5_sweep/planner.style={prox:0,pass:0,yield:0,group:1},run.seed=2:
    episodes: 4
    planned: 4
    label: sogudiff (group=+1)
    config_hash: aef880fb631b
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig5_sweep/planner.style={prox:0,pass:0,yield:0,group:0},run.seed=3:
    episodes: 4
    planned: 4
    label: sogudiff (neutral)
    config_hash: 3ad4087fbd6f
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig5_sweep/planner.style={prox:-1,pass:0,yield:0,group:0},run.seed=3:
    episodes: 4
    planned: 4
    label: sogudiff (prox=-1)
    config_hash: cd59fb3fbe75
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig5_sweep/planner.style={prox:-0.5,pass:0,yield:0,group:0},run.seed=3:
    episodes: 4
    planned: 4
    label: sogudiff (prox=-0.5)
    config_hash: f683d77af9bb
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig5_sweep/planner.style={prox:0.5,pass:0,yield:0,group:0},run.seed=3:
    episodes: 4
    planned: 4
    label: sogudiff (prox=+0.5)
    config_hash: 78f39420cff0
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig5_sweep/planner.style={prox:1,pass:0,yield:0,group:0},run.seed=3:
    episodes: 4
    planned: 4
    label: sogudiff (prox=+1)
    config_hash: 8cbf4851deb5
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig5_sweep/planner.style={prox:0,pass:-1,yield:0,group:0},run.seed=3:
    episodes: 4
    planned: 4
    label: sogudiff (pass=-1)
    config_hash: 3bf122a33c13
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig5_sweep/planner.style={prox:0,pass:-0.5,yield:0,group:0},run.seed=3:
    episodes: 4
    planned: 4
    label: sogudiff (pass=-0.5)
    config_hash: 7269d0e3dfc4
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig5_sweep/planner.style={prox:0,pass:0.5,yield:0,group:0},run.seed=3:
    episodes: 4
    planned: 4
    label: sogudiff (pass=+0.5)
    config_hash: a4177dfb718b
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig5_sweep/planner.style={prox:0,pass:1,yield:0,group:0},run.seed=3:
    episodes: 4
    planned: 4
    label: sogudiff (pass=+1)
    config_hash: c830e2e92a1e
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig5_sweep/planner.style={prox:0,pass:0,yield:-1,group:0},run.seed=3:
    episodes: 4
    planned: 4
    label: sogudiff (yield=-1)
    config_hash: 557afc92552d
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig5_sweep/planner.style={prox:0,pass:0,yield:-0.5,group:0},run.seed=3:
    episodes: 4
    planned: 4
    label: sogudiff (yield=-0.5)
    config_hash: b68801055a97
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig5_sweep/planner.style={prox:0,pass:0,yield:0.5,group:0},run.seed=3:
    episodes: 4
    planned: 4
    label: sogudiff (yield=+0.5)
    config_hash: 84d48b19ad33
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig5_sweep/planner.style={prox:0,pass:0,yield:1,group:0},run.seed=3:
    episodes: 4
    planned: 4
    label: sogudiff (yield=+1)
    config_hash: d4dcbdfc0630
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig5_sweep/planner.style={prox:0,pass:0,yield:0,group:-1},run.seed=3:
    episodes: 4
    planned: 4
    label: sogudiff (group=-1)
    config_hash: e47c89e4de8b
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig5_sweep/planner.style={prox:0,pass:0,yield:0,group:-0.5},run.seed=3:
    episodes: 4
    planned: 4
    label: sogudiff (group=-0.5)
    config_hash: 9ac6df73374a
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig5_sweep/planner.style={prox:0,pass:0,yield:0,group:0.5},run.seed=3:
    episodes: 4
    planned: 4
    label: sogudiff (group=+0.5)
    config_hash: 7997815020aa
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig5_sweep/planner.style={prox:0,pass:0,yield:0,group:1},run.seed=3:
    episodes: 4
    planned: 4
    label: sogudiff (group=+1)
    config_hash: 3a3bd6f93729
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig5_sweep/planner.style={prox:0,pass:0,yield:0,group:0},run.seed=4:
    episodes: 4
    planned: 4
    label: sogudiff (neutral)
    config_hash: 3a31558d47cc
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig5_sweep/planner.style={prox:-1,pass:0,yield:0,group:0},run.seed=4:
    episodes: 4
    planned: 4
    label: sogudiff (prox=-1)
    config_hash: 8ed56b8f51d3
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig5_sweep/planner.style={prox:-0.5,pass:0,yield:0,group:0},run.seed=4:
    episodes: 4
    planned: 4
    label: sogudiff (prox=-0.5)
    config_hash: 74a30eff447a
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig5_sweep/planner.style={prox:0.5,pass:0,yield:0,group:0},run.seed=4:
    episodes: 4
    planned: 4
    label: sogudiff (prox=+0.5)
    config_hash: 782a53a4d528
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig5_sweep/planner.style={prox:1,pass:0,yield:0,group:0},run.seed=4:
    episodes: 4
    planned: 4
    label: sogudiff (prox=+1)
    config_hash: c52febcd4154
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig5_sweep/planner.style={prox:0,pass:-1,yield:0,group:0},run.seed=4:
    episodes: 4
    planned: 4
    label: sogudiff (pass=-1)
    config_hash: 42f1f8e1ed57
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig5_sweep/planner.style={prox:0,pass:-0.5,yield:0,group:0},run.seed=4:
    episodes: 4
    planned: 4
    label: sogudiff (pass=-0.5)
    config_hash: f54f4d6ad7e8
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig5_sweep/planner.style={prox:0,pass:0.5,yield:0,group:0},run.seed=4:
    episodes: 4
    planned: 4
    label: sogudiff (pass=+0.5)
    config_hash: 425637fe05d9
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig5_sweep/planner.style={prox:0,pass:1,yield:0,group:0},run.seed=4:
    episodes: 4
    planned: 4
    label: sogudiff (pass=+1)
    config_hash: bcf84063c7f9
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig5_sweep/planner.style={prox:0,pass:0,yield:-1,group:0},run.seed=4:
    episodes: 4
    planned: 4
    label: sogudiff (yield=-1)
    config_hash: e502c8223b7a
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig5_sweep/planner.style={prox:0,pass:0,yield:-0.5,group:0},run.seed=4:
    episodes: 4
    planned: 4
    label: sogudiff (yield=-0.5)
    config_hash: d25810ae52c2
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig5_sweep/planner.style={prox:0,pass:0,yield:0.5,group:0},run.seed=4:
    episodes: 4
    planned: 4
    label: sogudiff (yield=+0.5)
    config_hash: f3bdbdfd270e
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig5_sweep/planner.style={prox:0,pass:0,yield:1,group:0},run.seed=4:
    episodes: 4
    planned: 4
    label: sogudiff (yield=+1)
    config_hash: d0d20636b843
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig5_sweep/planner.style={prox:0,pass:0,yield:0,group:-1},run.seed=4:
    episodes: 4
    planned: 4
    label: sogudiff (group=-1)
    config_hash: 463b0e623ae6
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig5_sweep/planner.style={prox:0,pass:0,yield:0,group:-0.5},run.seed=4:
    episodes: 4
    planned: 4
    label: sogudiff (group=-0.5)
    config_hash: 8910f83c7c8c
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig5_sweep/planner.style={prox:0,pass:0,yield:0,group:0.5},run.seed=4:
    episodes: 4
    planned: 4
    label: sogudiff (group=+0.5)
    config_hash: 37f5ff64c514
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig5_sweep/planner.style={prox:0,pass:0,yield:0,group:1},run.seed=4:
    episodes: 4
    planned: 4
    label: sogudiff (group=+1)
    config_hash: 8d472efe8b9c
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig5_sweep/planner.style={prox:0,pass:0,yield:0,group:0},run.seed=5:
    episodes: 4
    planned: 4
    label: sogudiff (neutral)
    config_hash: b31f886d3810
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig5_sweep/planner.style={prox:-1,pass:0,yield:0,group:0},run.seed=5:
    episodes: 4
    planned: 4
    label: sogudiff (prox=-1)
    config_hash: 0eb11e7ddd28
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig5_sweep/planner.style={prox:-0.5,pass:0,yield:0,group:0},run.seed=5:
    episodes: 4
    planned: 4
    label: sogudiff (prox=-0.5)
    config_hash: a958bd54c6ba
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig5_sweep/planner.style={prox:0.5,pass:0,yield:0,group:0},run.seed=5:
    episodes: 4
    planned: 4
    label: sogudiff (prox=+0.5)
    config_hash: f0b25226b939
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig5_sweep/planner.style={prox:1,pass:0,yield:0,group:0},run.seed=5:
    episodes: 4
    planned: 4
    label: sogudiff (prox=+1)
    config_hash: 61a7870184b3
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig5_sweep/planner.style={prox:0,pass:-1,yield:0,group:0},run.seed=5:
    episodes: 4
    planned: 4
    label: sogudiff (pass=-1)
    config_hash: 21a39d7d75db
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig5_sweep/planner.style={prox:0,pass:-0.5,yield:0,group:0},run.seed=5:
    episodes: 4
    planned: 4
    label: sogudiff (pass=-0.5)
    config_hash: bbcf6c6f6e84
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig5_sweep/planner.style={prox:0,pass:0.5,yield:0,group:0},run.seed=5:
    episodes: 4
    planned: 4
    label: sogudiff (pass=+0.5)
    config_hash: b83f71ee7a96
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig5_sweep/planner.style={prox:0,pass:1,yield:0,group:0},run.seed=5:
    episodes: 4
    planned: 4
    label: sogudiff (pass=+1)
    config_hash: ad64a8912674
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig5_sweep/planner.style={prox:0,pass:0,yield:-1,group:0},run.seed=5:
    episodes: 4
    planned: 4
    label: sogudiff (yield=-1)
    config_hash: 69f061c6bd06
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig5_sweep/planner.style={prox:0,pass:0,yield:-0.5,group:0},run.seed=5:
    episodes: 4
    planned: 4
    label: sogudiff (yield=-0.5)
    config_hash: 195e9116438c
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig5_sweep/planner.style={prox:0,pass:0,yield:0.5,group:0},run.seed=5:
    episodes: 4
    planned: 4
    label: sogudiff (yield=+0.5)
    config_hash: cda702a8f7f3
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig5_sweep/planner.style={prox:0,pass:0,yield:1,group:0},run.seed=5:
    episodes: 4
    planned: 4
    label: sogudiff (yield=+1)
    config_hash: a7caafeee00e
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig5_sweep/planner.style={prox:0,pass:0,yield:0,group:-1},run.seed=5:
    episodes: 4
    planned: 4
    label: sogudiff (group=-1)
    config_hash: 8ea6bee92e96
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig5_sweep/planner.style={prox:0,pass:0,yield:0,group:-0.5},run.seed=5:
    episodes: 4
    planned: 4
    label: sogudiff (group=-0.5)
    config_hash: b3c44c32fe3c
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig5_sweep/planner.style={prox:0,pass:0,yield:0,group:0.5},run.seed=5:
    episodes: 4
    planned: 4
    label: sogudiff (group=+0.5)
    config_hash: 4d703fad2539
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig5_sweep/planner.style={prox:0,pass:0,yield:0,group:1},run.seed=5:
    episodes: 4
    planned: 4
    label: sogudiff (group=+1)
    config_hash: 5cb945ad6f1d
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig5_sweep/planner.style={prox:0,pass:0,yield:0,group:0},run.seed=6:
    episodes: 4
    planned: 4
    label: sogudiff (neutral)
    config_hash: e9c495f65151
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig5_sweep/planner.style={prox:-1,pass:0,yield:0,group:0},run.seed=6:
    episodes: 4
    planned: 4
    label: sogudiff (prox=-1)
    config_hash: d148238b17bc
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig5_sweep/planner.style={prox:-0.5,pass:0,yield:0,group:0},run.seed=6:
    episodes: 4
    planned: 4
    label: sogudiff (prox=-0.5)
    config_hash: 09e41bc5a142
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig5_sweep/planner.style={prox:0.5,pass:0,yield:0,group:0},run.seed=6:
    episodes: 4
    planned: 4
    label: sogudiff (prox=+0.5)
    config_hash: 98310758c2f6
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig5_sweep/planner.style={prox:1,pass:0,yield:0,group:0},run.seed=6:
    episodes: 4
    planned: 4
    label: sogudiff (prox=+1)
    config_hash: aa040727ecf7
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig5_sweep/planner.style={prox:0,pass:-1,yield:0,group:0},run.seed=6:
    episodes: 4
    planned: 4
    label: sogudiff (pass=-1)
    config_hash: ff4d9f4ea826
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig5_sweep/planner.style={prox:0,pass:-0.5,yield:0,group:0},run.seed=6:
    episodes: 4
    planned: 4
    label: sogudiff (pass=-0.5)
    config_hash: 8a689774a96e
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig5_sweep/planner.style={prox:0,pass:0.5,yield:0,group:0},run.seed=6:
    episodes: 4
    planned: 4
    label: sogudiff (pass=+0.5)
    config_hash: 6fee4d812494
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig5_sweep/planner.style={prox:0,pass:1,yield:0,group:0},run.seed=6:
    episodes: 4
    planned: 4
    label: sogudiff (pass=+1)
    config_hash: 632399a6c51d
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig5_sweep/planner.style={prox:0,pass:0,yield:-1,group:0},run.seed=6:
    episodes: 4
    planned: 4
    label: sogudiff (yield=-1)
    config_hash: 70154ce3b6fb
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig5_sweep/planner.style={prox:0,pass:0,yield:-0.5,group:0},run.seed=6:
    episodes: 4
    planned: 4
    label: sogudiff (yield=-0.5)
    config_hash: 41f9e35d3a99
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig5_sweep/planner.style={prox:0,pass:0,yield:0.5,group:0},run.seed=6:
    episodes: 4
    planned: 4
    label: sogudiff (yield=+0.5)
    config_hash: 6e6489c3ac65
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig5_sweep/planner.style={prox:0,pass:0,yield:1,group:0},run.seed=6:
    episodes: 4
    planned: 4
    label: sogudiff (yield=+1)
    config_hash: 11868296c0d4
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig5_sweep/planner.style={prox:0,pass:0,yield:0,group:-1},run.seed=6:
    episodes: 4
    planned: 4
    label: sogudiff (group=-1)
    config_hash: 9d5fc46781b7
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig5_sweep/planner.style={prox:0,pass:0,yield:0,group:-0.5},run.seed=6:
    episodes: 4
    planned: 4
    label: sogudiff (group=-0.5)
    config_hash: ed1b2a8cd4a6
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig5_sweep/planner.style={prox:0,pass:0,yield:0,group:0.5},run.seed=6:
    episodes: 4
    planned: 4
    label: sogudiff (group=+0.5)
    config_hash: e5c5082e5ca6
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig5_sweep/planner.style={prox:0,pass:0,yield:0,group:1},run.seed=6:
    episodes: 4
    planned: 4
    label: sogudiff (group=+1)
    config_hash: 27d400b8eb21
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig5_sweep/planner.style={prox:0,pass:0,yield:0,group:0},run.seed=7:
    episodes: 4
    planned: 4
    label: sogudiff (neutral)
    config_hash: a9630f96feae
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig5_sweep/planner.style={prox:-1,pass:0,yield:0,group:0},run.seed=7:
    episodes: 4
    planned: 4
    label: sogudiff (prox=-1)
    config_hash: b243ef00c791
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig5_sweep/planner.style={prox:-0.5,pass:0,yield:0,group:0},run.seed=7:
    episodes: 4
    planned: 4
    label: sogudiff (prox=-0.5)
    config_hash: 23c017f4e1b9
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig5_sweep/planner.style={prox:0.5,pass:0,yield:0,group:0},run.seed=7:
    episodes: 4
    planned: 4
    label: sogudiff (prox=+0.5)
    config_hash: cee549df56c2
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig5_sweep/planner.style={prox:1,pass:0,yield:0,group:0},run.seed=7:
    episodes: 4
    planned: 4
    label: sogudiff (prox=+1)
    config_hash: 52b97f4456fa
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig5_sweep/planner.style={prox:0,pass:-1,yield:0,group:0},run.seed=7:
    episodes: 4
    planned: 4
    label: sogudiff (pass=-1)
    config_hash: 560a6ba5314f
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig5_sweep/planner.style={prox:0,pass:-0.5,yield:0,group:0},run.seed=7:
    episodes: 4
    planned: 4
    label: sogudiff (pass=-0.5)
    config_hash: dfe3e69c6ba3
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig5_sweep/planner.style={prox:0,pass:0.5,yield:0,group:0},run.seed=7:
    episodes: 4
    planned: 4
    label: sogudiff (pass=+0.5)
    config_hash: dcd3fe6bf75a
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig5_sweep/planner.style={prox:0,pass:1,yield:0,group:0},run.seed=7:
    episodes: 4
    planned: 4
    label: sogudiff (pass=+1)
    config_hash: b6597225a656
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig5_sweep/planner.style={prox:0,pass:0,yield:-1,group:0},run.seed=7:
    episodes: 4
    planned: 4
    label: sogudiff (yield=-1)
    config_hash: 8baa89cf53e3
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig5_sweep/planner.style={prox:0,pass:0,yield:-0.5,group:0},run.seed=7:
    episodes: 4
    planned: 4
    label: sogudiff (yield=-0.5)
    config_hash: 0023c2c2b5a5
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig5_sweep/planner.style={prox:0,pass:0,yield:0.5,group:0},run.seed=7:
    episodes: 4
    planned: 4
    label: sogudiff (yield=+0.5)
    config_hash: 592885b72ed7
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig5_sweep/planner.style={prox:0,pass:0,yield:1,group:0},run.seed=7:
    episodes: 4
    planned: 4
    label: sogudiff (yield=+1)
    config_hash: 32c5bb48f69f
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig5_sweep/planner.style={prox:0,pass:0,yield:0,group:-1},run.seed=7:
    episodes: 4
    planned: 4
    label: sogudiff (group=-1)
    config_hash: eafca62f3bdd
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig5_sweep/planner.style={prox:0,pass:0,yield:0,group:-0.5},run.seed=7:
    episodes: 4
    planned: 4
    label: sogudiff (group=-0.5)
    config_hash: 7a92ff53e347
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig5_sweep/planner.style={prox:0,pass:0,yield:0,group:0.5},run.seed=7:
    episodes: 4
    planned: 4
    label: sogudiff (group=+0.5)
    config_hash: f04ad1c4e085
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig5_sweep/planner.style={prox:0,pass:0,yield:0,group:1},run.seed=7:
    episodes: 4
    planned: 4
    label: sogudiff (group=+1)
    config_hash: 62cc24abbfe3
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig5_sweep/planner.style={prox:0,pass:0,yield:0,group:0},run.seed=8:
    episodes: 4
    planned: 4
    label: sogudiff (neutral)
    config_hash: 4756045a3737
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig5_sweep/planner.style={prox:-1,pass:0,yield:0,group:0},run.seed=8:
    episodes: 4
    planned: 4
    label: sogudiff (prox=-1)
    config_hash: c1844c2f2438
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig5_sweep/planner.style={prox:-0.5,pass:0,yield:0,group:0},run.seed=8:
    episodes: 4
    planned: 4
    label: sogudiff (prox=-0.5)
    config_hash: 47a0828a4a79
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig5_sweep/planner.style={prox:0.5,pass:0,yield:0,group:0},run.seed=8:
    episodes: 4
    planned: 4
    label: sogudiff (prox=+0.5)
    config_hash: 43248de13bd7
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig5_sweep/planner.style={prox:1,pass:0,yield:0,group:0},run.seed=8:
    episodes: 4
    planned: 4
    label: sogudiff (prox=+1)
    config_hash: c7a5c795ddd0
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig5_sweep/planner.style={prox:0,pass:-1,yield:0,group:0},run.seed=8:
    episodes: 4
    planned: 4
    label: sogudiff (pass=-1)
    config_hash: c257bee10647
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig5_sweep/planner.style={prox:0,pass:-0.5,yield:0,group:0},run.seed=8:
    episodes: 4
    planned: 4
    label: sogudiff (pass=-0.5)
    config_hash: c3f2224b7f02
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig5_sweep/planner.style={prox:0,pass:0.5,yield:0,group:0},run.seed=8:
    episodes: 4
    planned: 4
    label: sogudiff (pass=+0.5)
    config_hash: 29cbc2c216e2
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig5_sweep/planner.style={prox:0,pass:1,yield:0,group:0},run.seed=8:
    episodes: 4
    planned: 4
    label: sogudiff (pass=+1)
    config_hash: 707926ca575c
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig5_sweep/planner.style={prox:0,pass:0,yield:-1,group:0},run.seed=8:
    episodes: 4
    planned: 4
    label: sogudiff (yield=-1)
    config_hash: f446ed5e92cb
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig5_sweep/planner.style={prox:0,pass:0,yield:-0.5,group:0},run.seed=8:
    episodes: 4
    planned: 4
    label: sogudiff (yield=-0.5)
    config_hash: a07f21235063
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig5_sweep/planner.style={prox:0,pass:0,yield:0.5,group:0},run.seed=8:
    episodes: 4
    planned: 4
    label: sogudiff (yield=+0.5)
    config_hash: 8e568113be74
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig5_sweep/planner.style={prox:0,pass:0,yield:1,group:0},run.seed=8:
    episodes: 4
    planned: 4
    label: sogudiff (yield=+1)
    config_hash: 7cec21914201
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig5_sweep/planner.style={prox:0,pass:0,yield:0,group:-1},run.seed=8:
    episodes: 4
    planned: 4
    label: sogudiff (group=-1)
    config_hash: 3f12d68e3859
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig5_sweep/planner.style={prox:0,pass:0,yield:0,group:-0.5},run.seed=8:
    episodes: 4
    planned: 4
    label: sogudiff (group=-0.5)
    config_hash: 7d036b3f35b4
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig5_sweep/planner.style={prox:0,pass:0,yield:0,group:0.5},run.seed=8:
    episodes: 4
    planned: 4
    label: sogudiff (group=+0.5)
    config_hash: 6a8dc4e10335
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig5_sweep/planner.style={prox:0,pass:0,yield:0,group:1},run.seed=8:
    episodes: 4
    planned: 4
    label: sogudiff (group=+1)
    config_hash: df298548016b
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig5_sweep/planner.style={prox:0,pass:0,yield:0,group:0},run.seed=9:
    episodes: 4
    planned: 4
    label: sogudiff (neutral)
    config_hash: 6dcfee903bd0
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig5_sweep/planner.style={prox:-1,pass:0,yield:0,group:0},run.seed=9:
    episodes: 4
    planned: 4
    label: sogudiff (prox=-1)
    config_hash: 11b63ce8b9a0
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig5_sweep/planner.style={prox:-0.5,pass:0,yield:0,group:0},run.seed=9:
    episodes: 4
    planned: 4
    label: sogudiff (prox=-0.5)
    config_hash: 988322fa0121
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig5_sweep/planner.style={prox:0.5,pass:0,yield:0,group:0},run.seed=9:
    episodes: 4
    planned: 4
    label: sogudiff (prox=+0.5)
    config_hash: a7d2190527d8
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig5_sweep/planner.style={prox:1,pass:0,yield:0,group:0},run.seed=9:
    episodes: 4
    planned: 4
    label: sogudiff (prox=+1)
    config_hash: 1b21a48ba0d3
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig5_sweep/planner.style={prox:0,pass:-1,yield:0,group:0},run.seed=9:
    episodes: 4
    planned: 4
    label: sogudiff (pass=-1)
    config_hash: c4d66e3ca8c0
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig5_sweep/planner.style={prox:0,pass:-0.5,yield:0,group:0},run.seed=9:
    episodes: 4
    planned: 4
    label: sogudiff (pass=-0.5)
    config_hash: dd12b718264a
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig5_sweep/planner.style={prox:0,pass:0.5,yield:0,group:0},run.seed=9:
    episodes: 4
    planned: 4
    label: sogudiff (pass=+0.5)
    config_hash: 269153f35df3
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig5_sweep/planner.style={prox:0,pass:1,yield:0,group:0},run.seed=9:
    episodes: 4
    planned: 4
    label: sogudiff (pass=+1)
    config_hash: f59a9a54ba45
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig5_sweep/planner.style={prox:0,pass:0,yield:-1,group:0},run.seed=9:
    episodes: 4
    planned: 4
    label: sogudiff (yield=-1)
    config_hash: 305e507d532d
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig5_sweep/planner.style={prox:0,pass:0,yield:-0.5,group:0},run.seed=9:
    episodes: 4
    planned: 4
    label: sogudiff (yield=-0.5)
    config_hash: 211934b6798d
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig5_sweep/planner.style={prox:0,pass:0,yield:0.5,group:0},run.seed=9:
    episodes: 4
    planned: 4
    label: sogudiff (yield=+0.5)
    config_hash: b2ffd5c3e920
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig5_sweep/planner.style={prox:0,pass:0,yield:1,group:0},run.seed=9:
    episodes: 4
    planned: 4
    label: sogudiff (yield=+1)
    config_hash: 7eb5551c1878
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig5_sweep/planner.style={prox:0,pass:0,yield:0,group:-1},run.seed=9:
    episodes: 4
    planned: 4
    label: sogudiff (group=-1)
    config_hash: b3f60945dbb2
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig5_sweep/planner.style={prox:0,pass:0,yield:0,group:-0.5},run.seed=9:
    episodes: 4
    planned: 4
    label: sogudiff (group=-0.5)
    config_hash: 400e60e75e41
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig5_sweep/planner.style={prox:0,pass:0,yield:0,group:0.5},run.seed=9:
    episodes: 4
    planned: 4
    label: sogudiff (group=+0.5)
    config_hash: 16154bbf9627
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig5_sweep/planner.style={prox:0,pass:0,yield:0,group:1},run.seed=9:
    episodes: 4
    planned: 4
    label: sogudiff (group=+1)
    config_hash: 33db08108e86
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig3_compose/planner.style={prox:0,pass:0,yield:0,group:0},run.seed=0:
    episodes: 4
    planned: 4
    label: sogudiff (neutral)
    config_hash: e1f721551106
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig3_compose/planner.style={prox:-1,pass:0,yield:0,group:1},run.seed=0:
    episodes: 4
    planned: 4
    label: sogudiff (prox=-1, group=+1)
    config_hash: 0640a8388b1d
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig3_compose/planner.style={prox:0,pass:1,yield:1,group:0},run.seed=0:
    episodes: 4
    planned: 4
    label: sogudiff (pass=+1, yield=+1)
    config_hash: caeb517b0a99
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig3_compose/planner.style={prox:1,pass:-1,yield:-1,group:0},run.seed=0:
    episodes: 4
    planned: 4
    label: sogudiff (prox=+1, pass=-1, yield=-1)
    config_hash: 54bd94bed93b
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig3_compose/planner.style={prox:0,pass:-1,yield:1,group:-1},run.seed=0:
    episodes: 4
    planned: 4
    label: sogudiff (pass=-1, yield=+1, group=-1)
    config_hash: 618fe2832881
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig3_compose/planner.style={prox:1,pass:1,yield:1,group:1},run.seed=0:
    episodes: 4
    planned: 4
    label: sogudiff (prox=+1, pass=+1, yield=+1, group=+1)
    config_hash: a1694ec0f75c
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig3_compose/planner.style={prox:-1,pass:-1,yield:-1,group:-1},run.seed=0:
    episodes: 4
    planned: 4
    label: sogudiff (prox=-1, pass=-1, yield=-1, group=-1)
    config_hash: 9768e6dd6282
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig3_compose/planner.style={prox:0,pass:0,yield:0,group:0},run.seed=1:
    episodes: 4
    planned: 4
    label: sogudiff (neutral)
    config_hash: b337ac874767
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig3_compose/planner.style={prox:-1,pass:0,yield:0,group:1},run.seed=1:
    episodes: 4
    planned: 4
    label: sogudiff (prox=-1, group=+1)
    config_hash: 6868b38aaa63
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig3_compose/planner.style={prox:0,pass:1,yield:1,group:0},run.seed=1:
    episodes: 4
    planned: 4
    label: sogudiff (pass=+1, yield=+1)
    config_hash: 6edfb285e045
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig3_compose/planner.style={prox:1,pass:-1,yield:-1,group:0},run.seed=1:
    episodes: 4
    planned: 4
    label: sogudiff (prox=+1, pass=-1, yield=-1)
    config_hash: 635e8b43b267
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig3_compose/planner.style={prox:0,pass:-1,yield:1,group:-1},run.seed=1:
    episodes: 4
    planned: 4
    label: sogudiff (pass=-1, yield=+1, group=-1)
    config_hash: 3d3a44342aa9
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig3_compose/planner.style={prox:1,pass:1,yield:1,group:1},run.seed=1:
    episodes: 4
    planned: 4
    label: sogudiff (prox=+1, pass=+1, yield=+1, group=+1)
    config_hash: 2c7065dabb0b
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig3_compose/planner.style={prox:-1,pass:-1,yield:-1,group:-1},run.seed=1:
    episodes: 4
    planned: 4
    label: sogudiff (prox=-1, pass=-1, yield=-1, group=-1)
    config_hash: a8dd1f2a761d
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig3_compose/planner.style={prox:0,pass:0,yield:0,group:0},run.seed=2:
    episodes: 4
    planned: 4
    label: sogudiff (neutral)
    config_hash: 0318f3b3db23
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig3_compose/planner.style={prox:-1,pass:0,yield:0,group:1},run.seed=2:
    episodes: 4
    planned: 4
    label: sogudiff (prox=-1, group=+1)
    config_hash: f9ef8067eee4
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig3_compose/planner.style={prox:0,pass:1,yield:1,group:0},run.seed=2:
    episodes: 4
    planned: 4
    label: sogudiff (pass=+1, yield=+1)
    config_hash: 591e95c891d3
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig3_compose/planner.style={prox:1,pass:-1,yield:-1,group:0},run.seed=2:
    episodes: 4
    planned: 4
    label: sogudiff (prox=+1, pass=-1, yield=-1)
    config_hash: 696c3aadde2e
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig3_compose/planner.style={prox:0,pass:-1,yield:1,group:-1},run.seed=2:
    episodes: 4
    planned: 4
    label: sogudiff (pass=-1, yield=+1, group=-1)
    config_hash: 7f75e12e65ee
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig3_compose/planner.style={prox:1,pass:1,yield:1,group:1},run.seed=2:
    episodes: 4
    planned: 4
    label: sogudiff (prox=+1, pass=+1, yield=+1, group=+1)
    config_hash: 017fb3a642d2
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig3_compose/planner.style={prox:-1,pass:-1,yield:-1,group:-1},run.seed=2:
    episodes: 4
    planned: 4
    label: sogudiff (prox=-1, pass=-1, yield=-1, group=-1)
    config_hash: 147f88371aac
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig3_compose/planner.style={prox:0,pass:0,yield:0,group:0},run.seed=3:
    episodes: 4
    planned: 4
    label: sogudiff (neutral)
    config_hash: 3ad4087fbd6f
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig3_compose/planner.style={prox:-1,pass:0,yield:0,group:1},run.seed=3:
    episodes: 4
    planned: 4
    label: sogudiff (prox=-1, group=+1)
    config_hash: c8ed6bc10153
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig3_compose/planner.style={prox:0,pass:1,yield:1,group:0},run.seed=3:
    episodes: 4
    planned: 4
    label: sogudiff (pass=+1, yield=+1)
    config_hash: 27588424ac8a
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig3_compose/planner.style={prox:1,pass:-1,yield:-1,group:0},run.seed=3:
    episodes: 4
    planned: 4
    label: sogudiff (prox=+1, pass=-1, yield=-1)
    config_hash: acc67f96c562
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig3_compose/planner.style={prox:0,pass:-1,yield:1,group:-1},run.seed=3:
    episodes: 4
    planned: 4
    label: sogudiff (pass=-1, yield=+1, group=-1)
    config_hash: 415be4f21732
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig3_compose/planner.style={prox:1,pass:1,yield:1,group:1},run.seed=3:
    episodes: 4
    planned: 4
    label: sogudiff (prox=+1, pass=+1, yield=+1, group=+1)
    config_hash: 958983a9050f
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig3_compose/planner.style={prox:-1,pass:-1,yield:-1,group:-1},run.seed=3:
    episodes: 4
    planned: 4
    label: sogudiff (prox=-1, pass=-1, yield=-1, group=-1)
    config_hash: 898c7aa30ba8
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig3_compose/planner.style={prox:0,pass:0,yield:0,group:0},run.seed=4:
    episodes: 4
    planned: 4
    label: sogudiff (neutral)
    config_hash: 3a31558d47cc
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig3_compose/planner.style={prox:-1,pass:0,yield:0,group:1},run.seed=4:
    episodes: 4
    planned: 4
    label: sogudiff (prox=-1, group=+1)
    config_hash: 4cb48d9b97d5
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig3_compose/planner.style={prox:0,pass:1,yield:1,group:0},run.seed=4:
    episodes: 4
    planned: 4
    label: sogudiff (pass=+1, yield=+1)
    config_hash: e3aa02579400
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig3_compose/planner.style={prox:1,pass:-1,yield:-1,group:0},run.seed=4:
    episodes: 4
    planned: 4
    label: sogudiff (prox=+1, pass=-1, yield=-1)
    config_hash: 83f91b2894c8
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig3_compose/planner.style={prox:0,pass:-1,yield:1,group:-1},run.seed=4:
    episodes: 4
    planned: 4
    label: sogudiff (pass=-1, yield=+1, group=-1)
    config_hash: f220b74f0d31
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig3_compose/planner.style={prox:1,pass:1,yield:1,group:1},run.seed=4:
    episodes: 4
    planned: 4
    label: sogudiff (prox=+1, pass=+1, yield=+1, group=+1)
    config_hash: 818cf177da96
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig3_compose/planner.style={prox:-1,pass:-1,yield:-1,group:-1},run.seed=4:
    episodes: 4
    planned: 4
    label: sogudiff (prox=-1, pass=-1, yield=-1, group=-1)
    config_hash: 5d2ad0cff189
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig3_compose/planner.style={prox:0,pass:0,yield:0,group:0},run.seed=5:
    episodes: 4
    planned: 4
    label: sogudiff (neutral)
    config_hash: b31f886d3810
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig3_compose/planner.style={prox:-1,pass:0,yield:0,group:1},run.seed=5:
    episodes: 4
    planned: 4
    label: sogudiff (prox=-1, group=+1)
    config_hash: 96050e78a5b6
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig3_compose/planner.style={prox:0,pass:1,yield:1,group:0},run.seed=5:
    episodes: 4
    planned: 4
    label: sogudiff (pass=+1, yield=+1)
    config_hash: 99b26f6ad00d
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig3_compose/planner.style={prox:1,pass:-1,yield:-1,group:0},run.seed=5:
    episodes: 4
    planned: 4
    label: sogudiff (prox=+1, pass=-1, yield=-1)
    config_hash: be6077cdd6e1
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig3_compose/planner.style={prox:0,pass:-1,yield:1,group:-1},run.seed=5:
    episodes: 4
    planned: 4
    label: sogudiff (pass=-1, yield=+1, group=-1)
    config_hash: 09d89ebfaa5d
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig3_compose/planner.style={prox:1,pass:1,yield:1,group:1},run.seed=5:
    episodes: 4
    planned: 4
    label: sogudiff (prox=+1, pass=+1, yield=+1, group=+1)
    config_hash: e8c19fb1cd35
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig3_compose/planner.style={prox:-1,pass:-1,yield:-1,group:-1},run.seed=5:
    episodes: 4
    planned: 4
    label: sogudiff (prox=-1, pass=-1, yield=-1, group=-1)
    config_hash: 18c45193b16b
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig3_compose/planner.style={prox:0,pass:0,yield:0,group:0},run.seed=6:
    episodes: 4
    planned: 4
    label: sogudiff (neutral)
    config_hash: e9c495f65151
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig3_compose/planner.style={prox:-1,pass:0,yield:0,group:1},run.seed=6:
    episodes: 4
    planned: 4
    label: sogudiff (prox=-1, group=+1)
    config_hash: 86f1a51138be
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig3_compose/planner.style={prox:0,pass:1,yield:1,group:0},run.seed=6:
    episodes: 4
    planned: 4
    label: sogudiff (pass=+1, yield=+1)
    config_hash: cf77a90a5c62
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig3_compose/planner.style={prox:1,pass:-1,yield:-1,group:0},run.seed=6:
    episodes: 4
    planned: 4
    label: sogudiff (prox=+1, pass=-1, yield=-1)
    config_hash: 72bbeb1e43a9
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig3_compose/planner.style={prox:0,pass:-1,yield:1,group:-1},run.seed=6:
    episodes: 4
    planned: 4
    label: sogudiff (pass=-1, yield=+1, group=-1)
    config_hash: 9e15044eb734
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig3_compose/planner.style={prox:1,pass:1,yield:1,group:1},run.seed=6:
    episodes: 4
    planned: 4
    label: sogudiff (prox=+1, pass=+1, yield=+1, group=+1)
    config_hash: 6e91628c1526
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig3_compose/planner.style={prox:-1,pass:-1,yield:-1,group:-1},run.seed=6:
    episodes: 4
    planned: 4
    label: sogudiff (prox=-1, pass=-1, yield=-1, group=-1)
    config_hash: 918a5b3081f1
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig3_compose/planner.style={prox:0,pass:0,yield:0,group:0},run.seed=7:
    episodes: 4
    planned: 4
    label: sogudiff (neutral)
    config_hash: a9630f96feae
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig3_compose/planner.style={prox:-1,pass:0,yield:0,group:1},run.seed=7:
    episodes: 4
    planned: 4
    label: sogudiff (prox=-1, group=+1)
    config_hash: b389ae8edbe7
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig3_compose/planner.style={prox:0,pass:1,yield:1,group:0},run.seed=7:
    episodes: 4
    planned: 4
    label: sogudiff (pass=+1, yield=+1)
    config_hash: 1c399fe61352
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig3_compose/planner.style={prox:1,pass:-1,yield:-1,group:0},run.seed=7:
    episodes: 4
    planned: 4
    label: sogudiff (prox=+1, pass=-1, yield=-1)
    config_hash: f2b0b540517b
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig3_compose/planner.style={prox:0,pass:-1,yield:1,group:-1},run.seed=7:
    episodes: 4
    planned: 4
    label: sogudiff (pass=-1, yield=+1, group=-1)
    config_hash: 03c62c0175f0
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig3_compose/planner.style={prox:1,pass:1,yield:1,group:1},run.seed=7:
    episodes: 4
    planned: 4
    label: sogudiff (prox=+1, pass=+1, yield=+1, group=+1)
    config_hash: ed05dd5c14e1
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig3_compose/planner.style={prox:-1,pass:-1,yield:-1,group:-1},run.seed=7:
    episodes: 4
    planned: 4
    label: sogudiff (prox=-1, pass=-1, yield=-1, group=-1)
    config_hash: 7f5758a772f2
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig3_compose/planner.style={prox:0,pass:0,yield:0,group:0},run.seed=8:
    episodes: 4
    planned: 4
    label: sogudiff (neutral)
    config_hash: 4756045a3737
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig3_compose/planner.style={prox:-1,pass:0,yield:0,group:1},run.seed=8:
    episodes: 4
    planned: 4
    label: sogudiff (prox=-1, group=+1)
    config_hash: 9fa29706468d
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig3_compose/planner.style={prox:0,pass:1,yield:1,group:0},run.seed=8:
    episodes: 4
    planned: 4
    label: sogudiff (pass=+1, yield=+1)
    config_hash: c22cca3a8661
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig3_compose/planner.style={prox:1,pass:-1,yield:-1,group:0},run.seed=8:
    episodes: 4
    planned: 4
    label: sogudiff (prox=+1, pass=-1, yield=-1)
    config_hash: f6452d1ed9bd
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig3_compose/planner.style={prox:0,pass:-1,yield:1,group:-1},run.seed=8:
    episodes: 4
    planned: 4
    label: sogudiff (pass=-1, yield=+1, group=-1)
    config_hash: 08dbfc498f61
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig3_compose/planner.style={prox:1,pass:1,yield:1,group:1},run.seed=8:
    episodes: 4
    planned: 4
    label: sogudiff (prox=+1, pass=+1, yield=+1, group=+1)
    config_hash: 87cab61392b1
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig3_compose/planner.style={prox:-1,pass:-1,yield:-1,group:-1},run.seed=8:
    episodes: 4
    planned: 4
    label: sogudiff (prox=-1, pass=-1, yield=-1, group=-1)
    config_hash: ba400bcef075
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig3_compose/planner.style={prox:0,pass:0,yield:0,group:0},run.seed=9:
    episodes: 4
    planned: 4
    label: sogudiff (neutral)
    config_hash: 6dcfee903bd0
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig3_compose/planner.style={prox:-1,pass:0,yield:0,group:1},run.seed=9:
    episodes: 4
    planned: 4
    label: sogudiff (prox=-1, group=+1)
    config_hash: 2adc24f72b5b
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig3_compose/planner.style={prox:0,pass:1,yield:1,group:0},run.seed=9:
    episodes: 4
    planned: 4
    label: sogudiff (pass=+1, yield=+1)
    config_hash: eb29ea1c0b11
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig3_compose/planner.style={prox:1,pass:-1,yield:-1,group:0},run.seed=9:
    episodes: 4
    planned: 4
    label: sogudiff (prox=+1, pass=-1, yield=-1)
    config_hash: b2e584eb37b1
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig3_compose/planner.style={prox:0,pass:-1,yield:1,group:-1},run.seed=9:
    episodes: 4
    planned: 4
    label: sogudiff (pass=-1, yield=+1, group=-1)
    config_hash: 6169e77427b1
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig3_compose/planner.style={prox:1,pass:1,yield:1,group:1},run.seed=9:
    episodes: 4
    planned: 4
    label: sogudiff (prox=+1, pass=+1, yield=+1, group=+1)
    config_hash: 52e8369369da
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
  fig3_compose/planner.style={prox:-1,pass:-1,yield:-1,group:-1},run.seed=9:
    episodes: 4
    planned: 4
    label: sogudiff (prox=-1, pass=-1, yield=-1, group=-1)
    config_hash: 32352430ecd3
    suite:
    - geometric_fig4
    commits:
    - 47d26e347186
    errors: 0
sessions:
- started: '2026-12-17T20:41:17+00:00'
  commit: 47d26e347186
  machine:
    cpu: AMD EPYC
    cores: 2
    isa:
    - avx2
    python: 3.11.7
    torch: 2.13.0+cpu
    numpy: 2.4.6
  wall_time_s: 2431.3
