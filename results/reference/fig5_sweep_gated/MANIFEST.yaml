artefact: fig5_sweep_gated
title: 'Fig. 5 with the style gate (planner=sogudiff_gated): the same four scenes and 10 seeds'
command: python -m bench.release --only fig5_sweep_gated
runs:
- python -m bench.evaluate -m experiment=fig_sweep planner=sogudiff_gated planner.threads=1 hydra/launcher=joblib hydra.sweep.dir=results/reference/fig5_sweep_gated
status: complete
episodes: 680
planned_episodes: 680
wall_time_s: 777.5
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
  planner.style={prox:0,pass:0,yield:0,group:0},planner.threads=1,planner=sogudiff_gated,run.seed=0:
    episodes: 4
    planned: 4
    label: sogudiff (neutral)
    config_hash: ff631b2e97d1
    suite:
    - geometric_fig4
    commits:
    - 1e2d56d74705
    errors: 0
  planner.style={prox:-1,pass:0,yield:0,group:0},planner.threads=1,planner=sogudiff_gated,run.seed=0:
    episodes: 4
    planned: 4
    label: sogudiff (prox=-1)
    config_hash: 4b3a6fb39c1b
    suite:
    - geometric_fig4
    commits:
    - 1e2d56d74705
    errors: 0
  planner.style={prox:-0.5,pass:0,yield:0,group:0},planner.threads=1,planner=sogudiff_gated,run.seed=0:
    episodes: 4
    planned: 4
    label: sogudiff (prox=-0.5)
    config_hash: f4e3bfd4caad
    suite:
    - geometric_fig4
    commits:
    - 1e2d56d74705
    errors: 0
  planner.style={prox:0.5,pass:0,yield:0,group:0},planner.threads=1,planner=sogudiff_gated,run.seed=0:
    episodes: 4
    planned: 4
    label: sogudiff (prox=+0.5)
    config_hash: 8e72b38b089c
    suite:
    - geometric_fig4
    commits:
    - 1e2d56d74705
    errors: 0
  planner.style={prox:1,pass:0,yield:0,group:0},planner.threads=1,planner=sogudiff_gated,run.seed=0:
    episodes: 4
    planned: 4
    label: sogudiff (prox=+1)
    config_hash: 6eeaa6ff1f49
    suite:
    - geometric_fig4
    commits:
    - 1e2d56d74705
    errors: 0
  planner.style={prox:0,pass:-1,yield:0,group:0},planner.threads=1,planner=sogudiff_gated,run.seed=0:
    episodes: 4
    planned: 4
    label: sogudiff (pass=-1)
    config_hash: 58efc17002b0
    suite:
    - geometric_fig4
    commits:
    - 1e2d56d74705
    errors: 0
  planner.style={prox:0,pass:-0.5,yield:0,group:0},planner.threads=1,planner=sogudiff_gated,run.seed=0:
    episodes: 4
    planned: 4
    label: sogudiff (pass=-0.5)
    config_hash: 90c925bc5f79
    suite:
    - geometric_fig4
    commits:
    - 1e2d56d74705
    errors: 0
  planner.style={prox:0,pass:0.5,yield:0,group:0},planner.threads=1,planner=sogudiff_gated,run.seed=0:
    episodes: 4
    planned: 4
    label: sogudiff (pass=+0.5)
    config_hash: a7ecd770b01a
    suite:
    - geometric_fig4
    commits:
    - 1e2d56d74705
    errors: 0
  planner.style={prox:0,pass:1,yield:0,group:0},planner.threads=1,planner=sogudiff_gated,run.seed=0:
    episodes: 4
    planned: 4
    label: sogudiff (pass=+1)
    config_hash: eddf77082b6c
    suite:
    - geometric_fig4
    commits:
    - 1e2d56d74705
    errors: 0
  planner.style={prox:0,pass:0,yield:-1,group:0},planner.threads=1,planner=sogudiff_gated,run.seed=0:
    episodes: 4
    planned: 4
    label: sogudiff (yield=-1)
    config_hash: e664632031ec
    suite:
    - geometric_fig4
    commits:
    - 1e2d56d74705
    errors: 0
  planner.style={prox:0,pass:0,yield:-0.5,group:0},planner.threads=1,planner=sogudiff_gated,run.seed=0:
    episodes: 4
    planned: 4
    label: sogudiff (yield=-0.5)
    config_hash: 505e61bb3002
    suite:
    - geometric_fig4
    commits:
    - 1e2d56d74705
    errors: 0
  planner.style={prox:0,pass:0,yield:0.5,group:0},planner.threads=1,planner=sogudiff_gated,run.seed=0:
    episodes: 4
    planned: 4
    label: sogudiff (yield=+0.5)
    config_hash: 2a58d7c94295
    suite:
    - geometric_fig4
    commits:
    - 1e2d56d74705
    errors: 0
  planner.style={prox:0,pass:0,yield:1,group:0},planner.threads=1,planner=sogudiff_gated,run.seed=0:
    episodes: 4
    planned: 4
    label: sogudiff (yield=+1)
    config_hash: 30ff7f71f52e
    suite:
    - geometric_fig4
    commits:
    - 1e2d56d74705
    errors: 0
  planner.style={prox:0,pass:0,yield:0,group:-1},planner.threads=1,planner=sogudiff_gated,run.seed=0:
    episodes: 4
    planned: 4
    label: sogudiff (group=-1)
    config_hash: a3f51b265d48
    suite:
    - geometric_fig4
    commits:
    - 1e2d56d74705
    errors: 0
  planner.style={prox:0,pass:0,yield:0,group:-0.5},planner.threads=1,planner=sogudiff_gated,run.seed=0:
    episodes: 4
    planned: 4
    label: sogudiff (group=-0.5)
    config_hash: 76962ed978e9
    suite:
    - geometric_fig4
    commits:
    - 1e2d56d74705
    errors: 0
  planner.style={prox:0,pass:0,yield:0,group:0.5},planner.threads=1,planner=sogudiff_gated,run.seed=0:
    episodes: 4
    planned: 4
    label: sogudiff (group=+0.5)
    config_hash: f894e337c2ae
    suite:
    - geometric_fig4
    commits:
    - 1e2d56d74705
    errors: 0
  planner.style={prox:0,pass:0,yield:0,group:1},planner.threads=1,planner=sogudiff_gated,run.seed=0:
    episodes: 4
    planned: 4
    label: sogudiff (group=+1)
    config_hash: e7c228b8f3ed
    suite:
    - geometric_fig4
    commits:
    - 1e2d56d74705
    errors: 0
  planner.style={prox:0,pass:0,yield:0,group:0},planner.threads=1,planner=sogudiff_gated,run.seed=1:
    episodes: 4
    planned: 4
    label: sogudiff (neutral)
    config_hash: 2bde97dc5448
    suite:
    - geometric_fig4
    commits:
    - 1e2d56d74705
    errors: 0
  planner.style={prox:-1,pass:0,yield:0,group:0},planner.threads=1,planner=sogudiff_gated,run.seed=1:
    episodes: 4
    planned: 4
    label: sogudiff (prox=-1)
    config_hash: 44d6ee6ff93b
    suite:
    - geometric_fig4
    commits:
    - 1e2d56d74705
    errors: 0
  planner.style={prox:-0.5,pass:0,yield:0,group:0},planner.threads=1,planner=sogudiff_gated,run.seed=1:
    episodes: 4
    planned: 4
    label: sogudiff (prox=-0.5)
    config_hash: ad3268052c5e
    suite:
    - geometric_fig4
    commits:
    - 1e2d56d74705
    errors: 0
  planner.style={prox:0.5,pass:0,yield:0,group:0},planner.threads=1,planner=sogudiff_gated,run.seed=1:
    episodes: 4
    planned: 4
    label: sogudiff (prox=+0.5)
    config_hash: bb7cd909545f
    suite:
    - geometric_fig4
    commits:
    - 1e2d56d74705
    errors: 0
  planner.style={prox:1,pass:0,yield:0,group:0},planner.threads=1,planner=sogudiff_gated,run.seed=1:
    episodes: 4
    planned: 4
    label: sogudiff (prox=+1)
    config_hash: c8b2fbb6b9b5
    suite:
    - geometric_fig4
    commits:
    - 1e2d56d74705
    errors: 0
  planner.style={prox:0,pass:-1,yield:0,group:0},planner.threads=1,planner=sogudiff_gated,run.seed=1:
    episodes: 4
    planned: 4
    label: sogudiff (pass=-1)
    config_hash: d8c13cce04f9
    suite:
    - geometric_fig4
    commits:
    - 1e2d56d74705
    errors: 0
  planner.style={prox:0,pass:-0.5,yield:0,group:0},planner.threads=1,planner=sogudiff_gated,run.seed=1:
    episodes: 4
    planned: 4
    label: sogudiff (pass=-0.5)
    config_hash: 2dda9746d367
    suite:
    - geometric_fig4
    commits:
    - 1e2d56d74705
    errors: 0
  planner.style={prox:0,pass:0.5,yield:0,group:0},planner.threads=1,planner=sogudiff_gated,run.seed=1:
    episodes: 4
    planned: 4
    label: sogudiff (pass=+0.5)
    config_hash: 6433312845f2
    suite:
    - geometric_fig4
    commits:
    - 1e2d56d74705
    errors: 0
  planner.style={prox:0,pass:1,yield:0,group:0},planner.threads=1,planner=sogudiff_gated,run.seed=1:
    episodes: 4
    planned: 4
    label: sogudiff (pass=+1)
    config_hash: 7230e1f359b6
    suite:
    - geometric_fig4
    commits:
    - 1e2d56d74705
    errors: 0
  planner.style={prox:0,pass:0,yield:-1,group:0},planner.threads=1,planner=sogudiff_gated,run.seed=1:
    episodes: 4
    planned: 4
    label: sogudiff (yield=-1)
    config_hash: 0c970a5f4b60
    suite:
    - geometric_fig4
    commits:
    - 1e2d56d74705
    errors: 0
  planner.style={prox:0,pass:0,yield:-0.5,group:0},planner.threads=1,planner=sogudiff_gated,run.seed=1:
    episodes: 4
    planned: 4
    label: sogudiff (yield=-0.5)
    config_hash: cac2a65eb1ea
    suite:
    - geometric_fig4
    commits:
    - 1e2d56d74705
    errors: 0
  planner.style={prox:0,pass:0,yield:0.5,group:0},planner.threads=1,planner=sogudiff_gated,run.seed=1:
    episodes: 4
    planned: 4
    label: sogudiff (yield=+0.5)
    config_hash: e6eda490a9e0
    suite:
    - geometric_fig4
    commits:
    - 1e2d56d74705
    errors: 0
  planner.style={prox:0,pass:0,yield:1,group:0},planner.threads=1,planner=sogudiff_gated,run.seed=1:
    episodes: 4
    planned: 4
    label: sogudiff (yield=+1)
    config_hash: 3730b159072e
    suite:
    - geometric_fig4
    commits:
    - 1e2d56d74705
    errors: 0
  planner.style={prox:0,pass:0,yield:0,group:-1},planner.threads=1,planner=sogudiff_gated,run.seed=1:
    episodes: 4
    planned: 4
    label: sogudiff (group=-1)
    config_hash: 08cd78c599c9
    suite:
    - geometric_fig4
    commits:
    - 1e2d56d74705
    errors: 0
  planner.style={prox:0,pass:0,yield:0,group:-0.5},planner.threads=1,planner=sogudiff_gated,run.seed=1:
    episodes: 4
    planned: 4
    label: sogudiff (group=-0.5)
    config_hash: 6f5b9a19003a
    suite:
    - geometric_fig4
    commits:
    - 1e2d56d74705
    errors: 0
  planner.style={prox:0,pass:0,yield:0,group:0.5},planner.threads=1,planner=sogudiff_gated,run.seed=1:
    episodes: 4
    planned: 4
    label: sogudiff (group=+0.5)
    config_hash: 4d587eb443ff
    suite:
    - geometric_fig4
    commits:
    - 1e2d56d74705
    errors: 0
  planner.style={prox:0,pass:0,yield:0,group:1},planner.threads=1,planner=sogudiff_gated,run.seed=1:
    episodes: 4
    planned: 4
    label: sogudiff (group=+1)
    config_hash: 55b1e76c649d
    suite:
    - geometric_fig4
    commits:
    - 1e2d56d74705
    errors: 0
  planner.style={prox:0,pass:0,yield:0,group:0},planner.threads=1,planner=sogudiff_gated,run.seed=2:
    episodes: 4
    planned: 4
    label: sogudiff (neutral)
    config_hash: ef868ade2002
    suite:
    - geometric_fig4
    commits:
    - 1e2d56d74705
    errors: 0
  planner.style={prox:-1,pass:0,yield:0,group:0},planner.threads=1,planner=sogudiff_gated,run.seed=2:
    episodes: 4
    planned: 4
    label: sogudiff (prox=-1)
    config_hash: d39442030888
    suite:
    - geometric_fig4
    commits:
    - 1e2d56d74705
    errors: 0
  planner.style={prox:-0.5,pass:0,yield:0,group:0},planner.threads=1,planner=sogudiff_gated,run.seed=2:
    episodes: 4
    planned: 4
    label: sogudiff (prox=-0.5)
    config_hash: 1e22e99c8227
    suite:
    - geometric_fig4
    commits:
    - 1e2d56d74705
    errors: 0
  planner.style={prox:0.5,pass:0,yield:0,group:0},planner.threads=1,planner=sogudiff_gated,run.seed=2:
    episodes: 4
    planned: 4
    label: sogudiff (prox=+0.5)
    config_hash: 7fe7c100e633
    suite:
    - geometric_fig4
    commits:
    - 1e2d56d74705
    errors: 0
  planner.style={prox:1,pass:0,yield:0,group:0},planner.threads=1,planner=sogudiff_gated,run.seed=2:
    episodes: 4
    planned: 4
    label: sogudiff (prox=+1)
    config_hash: 6f8d2e96a42d
    suite:
    - geometric_fig4
    commits:
    - 1e2d56d74705
    errors: 0
  planner.style={prox:0,pass:-1,yield:0,group:0},planner.threads=1,planner=sogudiff_gated,run.seed=2:
    episodes: 4
    planned: 4
    label: sogudiff (pass=-1)
    config_hash: a911d41dcc0d
    suite:
    - geometric_fig4
    commits:
    - 1e2d56d74705
    errors: 0
  planner.style={prox:0,pass:-0.5,yield:0,group:0},planner.threads=1,planner=sogudiff_gated,run.seed=2:
    episodes: 4
    planned: 4
    label: sogudiff (pass=-0.5)
    config_hash: dac0af020310
    suite:
    - geometric_fig4
    commits:
    - 1e2d56d74705
    errors: 0
  planner.style={prox:0,pass:0.5,yield:0,group:0},planner.threads=1,planner=sogudiff_gated,run.seed=2:
    episodes: 4
    planned: 4
    label: sogudiff (pass=+0.5)
    config_hash: dd5f7f84bb65
    suite:
    - geometric_fig4
    commits:
    - 1e2d56d74705
    errors: 0
  planner.style={prox:0,pass:1,yield:0,group:0},planner.threads=1,planner=sogudiff_gated,run.seed=2:
    episodes: 4
    planned: 4
    label: sogudiff (pass=+1)
    config_hash: a62743764eab
    suite:
    - geometric_fig4
    commits:
    - 1e2d56d74705
    errors: 0
  planner.style={prox:0,pass:0,yield:-1,group:0},planner.threads=1,planner=sogudiff_gated,run.seed=2:
    episodes: 4
    planned: 4
    label: sogudiff (yield=-1)
    config_hash: 1101bd50300b
    suite:
    - geometric_fig4
    commits:
    - 1e2d56d74705
    errors: 0
  planner.style={prox:0,pass:0,yield:-0.5,group:0},planner.threads=1,planner=sogudiff_gated,run.seed=2:
    episodes: 4
    planned: 4
    label: sogudiff (yield=-0.5)
    config_hash: 35fb7ec9b55a
    suite:
    - geometric_fig4
    commits:
    - 1e2d56d74705
    errors: 0
  planner.style={prox:0,pass:0,yield:0.5,group:0},planner.threads=1,planner=sogudiff_gated,run.seed=2:
    episodes: 4
    planned: 4
    label: sogudiff (yield=+0.5)
    config_hash: 67fff44e7ccb
    suite:
    - geometric_fig4
    commits:
    - 1e2d56d74705
    errors: 0
  planner.style={prox:0,pass:0,yield:1,group:0},planner.threads=1,planner=sogudiff_gated,run.seed=2:
    episodes: 4
    planned: 4
    label: sogudiff (yield=+1)
    config_hash: 9760a1918a19
    suite:
    - geometric_fig4
    commits:
    - 1e2d56d74705
    errors: 0
  planner.style={prox:0,pass:0,yield:0,group:-1},planner.threads=1,planner=sogudiff_gated,run.seed=2:
    episodes: 4
    planned: 4
    label: sogudiff (group=-1)
    config_hash: 83e29736dc91
    suite:
    - geometric_fig4
    commits:
    - 1e2d56d74705
    errors: 0
  planner.style={prox:0,pass:0,yield:0,group:-0.5},planner.threads=1,planner=sogudiff_gated,run.seed=2:
    episodes: 4
    planned: 4
    label: sogudiff (group=-0.5)
    config_hash: 6ad19e59c0f0
    suite:
    - geometric_fig4
    commits:
    - 1e2d56d74705
    errors: 0
  planner.style={prox:0,pass:0,yield:0,group:0.5},planner.threads=1,planner=sogudiff_gated,run.seed=2:
    episodes: 4
    planned: 4
    label: sogudiff (group=+0.5)
    config_hash: 0a6dacd68837
    suite:
    - geometric_fig4
    commits:
    - 1e2d56d74705
    errors: 0
  planner.style={prox:0,pass:0,yield:0,group:1},planner.threads=1,planner=sogudiff_gated,run.seed=2:
    episodes: 4
    planned: 4
    label: sogudiff (group=+1)
    config_hash: c60e89b89002
    suite:
    - geometric_fig4
    commits:
    - 1e2d56d74705
    errors: 0
  planner.style={prox:0,pass:0,yield:0,group:0},planner.threads=1,planner=sogudiff_gated,run.seed=3:
    episodes: 4
    planned: 4
    label: sogudiff (neutral)
    config_hash: 952e470e99b1
    suite:
    - geometric_fig4
    commits:
    - 1e2d56d74705
    errors: 0
  planner.style={prox:-1,pass:0,yield:0,group:0},planner.threads=1,planner=sogudiff_gated,run.seed=3:
    episodes: 4
    planned: 4
    label: sogudiff (prox=-1)
    config_hash: 99de5c1c8bfa
    suite:
    - geometric_fig4
    commits:
    - 1e2d56d74705
    errors: 0
  planner.style={prox:-0.5,pass:0,yield:0,group:0},planner.threads=1,planner=sogudiff_gated,run.seed=3:
    episodes: 4
    planned: 4
    label: sogudiff (prox=-0.5)
    config_hash: 3354c6ae0c48
    suite:
    - geometric_fig4
    commits:
    - 1e2d56d74705
    errors: 0
  planner.style={prox:0.5,pass:0,yield:0,group:0},planner.threads=1,planner=sogudiff_gated,run.seed=3:
    episodes: 4
    planned: 4
    label: sogudiff (prox=+0.5)
    config_hash: ac523e8fa73c
    suite:
    - geometric_fig4
    commits:
    - 1e2d56d74705
    errors: 0
  planner.style={prox:1,pass:0,yield:0,group:0},planner.threads=1,planner=sogudiff_gated,run.seed=3:
    episodes: 4
    planned: 4
    label: sogudiff (prox=+1)
    config_hash: 8d850b8a4f98
    suite:
    - geometric_fig4
    commits:
    - 1e2d56d74705
    errors: 0
  planner.style={prox:0,pass:-1,yield:0,group:0},planner.threads=1,planner=sogudiff_gated,run.seed=3:
    episodes: 4
    planned: 4
    label: sogudiff (pass=-1)
    config_hash: 6ab734b5f7a3
    suite:
    - geometric_fig4
    commits:
    - 1e2d56d74705
    errors: 0
  planner.style={prox:0,pass:-0.5,yield:0,group:0},planner.threads=1,planner=sogudiff_gated,run.seed=3:
    episodes: 4
    planned: 4
    label: sogudiff (pass=-0.5)
    config_hash: bb717967b7d1
    suite:
    - geometric_fig4
    commits:
    - 1e2d56d74705
    errors: 0
  planner.style={prox:0,pass:0.5,yield:0,group:0},planner.threads=1,planner=sogudiff_gated,run.seed=3:
    episodes: 4
    planned: 4
    label: sogudiff (pass=+0.5)
    config_hash: 44b06123f45f
    suite:
    - geometric_fig4
    commits:
    - 1e2d56d74705
    errors: 0
  planner.style={prox:0,pass:1,yield:0,group:0},planner.threads=1,planner=sogudiff_gated,run.seed=3:
    episodes: 4
    planned: 4
    label: sogudiff (pass=+1)
    config_hash: c4c8abc3e57a
    suite:
    - geometric_fig4
    commits:
    - 1e2d56d74705
    errors: 0
  planner.style={prox:0,pass:0,yield:-1,group:0},planner.threads=1,planner=sogudiff_gated,run.seed=3:
    episodes: 4
    planned: 4
    label: sogudiff (yield=-1)
    config_hash: 0e47f4f0fc87
    suite:
    - geometric_fig4
    commits:
    - 1e2d56d74705
    errors: 0
  planner.style={prox:0,pass:0,yield:-0.5,group:0},planner.threads=1,planner=sogudiff_gated,run.seed=3:
    episodes: 4
    planned: 4
    label: sogudiff (yield=-0.5)
    config_hash: 35c6d1dbca8e
    suite:
    - geometric_fig4
    commits:
    - 1e2d56d74705
    errors: 0
  planner.style={prox:0,pass:0,yield:0.5,group:0},planner.threads=1,planner=sogudiff_gated,run.seed=3:
    episodes: 4
    planned: 4
    label: sogudiff (yield=+0.5)
    config_hash: 85abb5d8dcac
    suite:
    - geometric_fig4
    commits:
    - 1e2d56d74705
    errors: 0
  planner.style={prox:0,pass:0,yield:1,group:0},planner.threads=1,planner=sogudiff_gated,run.seed=3:
    episodes: 4
    planned: 4
    label: sogudiff (yield=+1)
    config_hash: 125b048d4fc2
    suite:
    - geometric_fig4
    commits:
    - 1e2d56d74705
    errors: 0
  planner.style={prox:0,pass:0,yield:0,group:-1},planner.threads=1,planner=sogudiff_gated,run.seed=3:
    episodes: 4
    planned: 4
    label: sogudiff (group=-1)
    config_hash: f178238b5a6b
    suite:
    - geometric_fig4
    commits:
    - 1e2d56d74705
    errors: 0
  planner.style={prox:0,pass:0,yield:0,group:-0.5},planner.threads=1,planner=sogudiff_gated,run.seed=3:
    episodes: 4
    planned: 4
    label: sogudiff (group=-0.5)
    config_hash: 42e7b0bdb3bb
    suite:
    - geometric_fig4
    commits:
    - 1e2d56d74705
    errors: 0
  planner.style={prox:0,pass:0,yield:0,group:0.5},planner.threads=1,planner=sogudiff_gated,run.seed=3:
    episodes: 4
    planned: 4
    label: sogudiff (group=+0.5)
    config_hash: 910170cc8c46
    suite:
    - geometric_fig4
    commits:
    - 1e2d56d74705
    errors: 0
  planner.style={prox:0,pass:0,yield:0,group:1},planner.threads=1,planner=sogudiff_gated,run.seed=3:
    episodes: 4
    planned: 4
    label: sogudiff (group=+1)
    config_hash: cd0614a2758f
    suite:
    - geometric_fig4
    commits:
    - 1e2d56d74705
    errors: 0
  planner.style={prox:0,pass:0,yield:0,group:0},planner.threads=1,planner=sogudiff_gated,run.seed=4:
    episodes: 4
    planned: 4
    label: sogudiff (neutral)
    config_hash: '473056138309'
    suite:
    - geometric_fig4
    commits:
    - 1e2d56d74705
    errors: 0
  planner.style={prox:-1,pass:0,yield:0,group:0},planner.threads=1,planner=sogudiff_gated,run.seed=4:
    episodes: 4
    planned: 4
    label: sogudiff (prox=-1)
    config_hash: 531bcaf0e704
    suite:
    - geometric_fig4
    commits:
    - 1e2d56d74705
    errors: 0
  planner.style={prox:-0.5,pass:0,yield:0,group:0},planner.threads=1,planner=sogudiff_gated,run.seed=4:
    episodes: 4
    planned: 4
    label: sogudiff (prox=-0.5)
    config_hash: 421156d60134
    suite:
    - geometric_fig4
    commits:
    - 1e2d56d74705
    errors: 0
  planner.style={prox:0.5,pass:0,yield:0,group:0},planner.threads=1,planner=sogudiff_gated,run.seed=4:
    episodes: 4
    planned: 4
    label: sogudiff (prox=+0.5)
    config_hash: 0ae6f9c61927
    suite:
    - geometric_fig4
    commits:
    - 1e2d56d74705
    errors: 0
  planner.style={prox:1,pass:0,yield:0,group:0},planner.threads=1,planner=sogudiff_gated,run.seed=4:
    episodes: 4
    planned: 4
    label: sogudiff (prox=+1)
    config_hash: 18ddbb5369cf
    suite:
    - geometric_fig4
    commits:
    - 1e2d56d74705
    errors: 0
  planner.style={prox:0,pass:-1,yield:0,group:0},planner.threads=1,planner=sogudiff_gated,run.seed=4:
    episodes: 4
    planned: 4
    label: sogudiff (pass=-1)
    config_hash: 01699dde1a9f
    suite:
    - geometric_fig4
    commits:
    - 1e2d56d74705
    errors: 0
  planner.style={prox:0,pass:-0.5,yield:0,group:0},planner.threads=1,planner=sogudiff_gated,run.seed=4:
    episodes: 4
    planned: 4
    label: sogudiff (pass=-0.5)
    config_hash: bb5e8c56ff44
    suite:
    - geometric_fig4
    commits:
    - 1e2d56d74705
    errors: 0
  planner.style={prox:0,pass:0.5,yield:0,group:0},planner.threads=1,planner=sogudiff_gated,run.seed=4:
    episodes: 4
    planned: 4
    label: sogudiff (pass=+0.5)
    config_hash: 52f9639cb598
    suite:
    - geometric_fig4
    commits:
    - 1e2d56d74705
    errors: 0
  planner.style={prox:0,pass:1,yield:0,group:0},planner.threads=1,planner=sogudiff_gated,run.seed=4:
    episodes: 4
    planned: 4
    label: sogudiff (pass=+1)
    config_hash: 4b07bb0a211b
    suite:
    - geometric_fig4
    commits:
    - 1e2d56d74705
    errors: 0
  planner.style={prox:0,pass:0,yield:-1,group:0},planner.threads=1,planner=sogudiff_gated,run.seed=4:
    episodes: 4
    planned: 4
    label: sogudiff (yield=-1)
    config_hash: 1f26c8d27bf6
    suite:
    - geometric_fig4
    commits:
    - 1e2d56d74705
    errors: 0
  planner.style={prox:0,pass:0,yield:-0.5,group:0},planner.threads=1,planner=sogudiff_gated,run.seed=4:
    episodes: 4
    planned: 4
    label: sogudiff (yield=-0.5)
    config_hash: c154206e5e70
    suite:
    - geometric_fig4
    commits:
    - 1e2d56d74705
    errors: 0
  planner.style={prox:0,pass:0,yield:0.5,group:0},planner.threads=1,planner=sogudiff_gated,run.seed=4:
    episodes: 4
    planned: 4
    label: sogudiff (yield=+0.5)
    config_hash: 150679c8cda1
    suite:
    - geometric_fig4
    commits:
    - 1e2d56d74705
    errors: 0
  planner.style={prox:0,pass:0,yield:1,group:0},planner.threads=1,planner=sogudiff_gated,run.seed=4:
    episodes: 4
    planned: 4
    label: sogudiff (yield=+1)
    config_hash: 0c572f1d5f82
    suite:
    - geometric_fig4
    commits:
    - 1e2d56d74705
    errors: 0
  planner.style={prox:0,pass:0,yield:0,group:-1},planner.threads=1,planner=sogudiff_gated,run.seed=4:
    episodes: 4
    planned: 4
    label: sogudiff (group=-1)
    config_hash: 8274ce6947b1
    suite:
    - geometric_fig4
    commits:
    - 1e2d56d74705
    errors: 0
  planner.style={prox:0,pass:0,yield:0,group:-0.5},planner.threads=1,planner=sogudiff_gated,run.seed=4:
    episodes: 4
    planned: 4
    label: sogudiff (group=-0.5)
    config_hash: 3c9bc8f3ff6b
    suite:
    - geometric_fig4
    commits:
    - 1e2d56d74705
    errors: 0
  planner.style={prox:0,pass:0,yield:0,group:0.5},planner.threads=1,planner=sogudiff_gated,run.seed=4:
    episodes: 4
    planned: 4
    label: sogudiff (group=+0.5)
    config_hash: 4ad3263c69c7
    suite:
    - geometric_fig4
    commits:
    - 1e2d56d74705
    errors: 0
  planner.style={prox:0,pass:0,yield:0,group:1},planner.threads=1,planner=sogudiff_gated,run.seed=4:
    episodes: 4
    planned: 4
    label: sogudiff (group=+1)
    config_hash: fc71e4bdb370
    suite:
    - geometric_fig4
    commits:
    - 1e2d56d74705
    errors: 0
  planner.style={prox:0,pass:0,yield:0,group:0},planner.threads=1,planner=sogudiff_gated,run.seed=5:
    episodes: 4
    planned: 4
    label: sogudiff (neutral)
    config_hash: 11d2a18a8704
    suite:
    - geometric_fig4
    commits:
    - 1e2d56d74705
    errors: 0
  planner.style={prox:-1,pass:0,yield:0,group:0},planner.threads=1,planner=sogudiff_gated,run.seed=5:
    episodes: 4
    planned: 4
    label: sogudiff (prox=-1)
    config_hash: 225499d8618d
    suite:
    - geometric_fig4
    commits:
    - 1e2d56d74705
    errors: 0
  planner.style={prox:-0.5,pass:0,yield:0,group:0},planner.threads=1,planner=sogudiff_gated,run.seed=5:
    episodes: 4
    planned: 4
    label: sogudiff (prox=-0.5)
    config_hash: fe0587ae8a52
    suite:
    - geometric_fig4
    commits:
    - 1e2d56d74705
    errors: 0
  planner.style={prox:0.5,pass:0,yield:0,group:0},planner.threads=1,planner=sogudiff_gated,run.seed=5:
    episodes: 4
    planned: 4
    label: sogudiff (prox=+0.5)
    config_hash: a41a30ed82fb
    suite:
    - geometric_fig4
    commits:
    - 1e2d56d74705
    errors: 0
  planner.style={prox:1,pass:0,yield:0,group:0},planner.threads=1,planner=sogudiff_gated,run.seed=5:
    episodes: 4
    planned: 4
    label: sogudiff (prox=+1)
    config_hash: 40c04b88e023
    suite:
    - geometric_fig4
    commits:
    - 1e2d56d74705
    errors: 0
  planner.style={prox:0,pass:-1,yield:0,group:0},planner.threads=1,planner=sogudiff_gated,run.seed=5:
    episodes: 4
    planned: 4
    label: sogudiff (pass=-1)
    config_hash: 0600b52f6654
    suite:
    - geometric_fig4
    commits:
    - 1e2d56d74705
    errors: 0
  planner.style={prox:0,pass:-0.5,yield:0,group:0},planner.threads=1,planner=sogudiff_gated,run.seed=5:
    episodes: 4
    planned: 4
    label: sogudiff (pass=-0.5)
    config_hash: 373128f7847f
    suite:
    - geometric_fig4
    commits:
    - 1e2d56d74705
    errors: 0
  planner.style={prox:0,pass:0.5,yield:0,group:0},planner.threads=1,planner=sogudiff_gated,run.seed=5:
    episodes: 4
    planned: 4
    label: sogudiff (pass=+0.5)
    config_hash: 0d34625fb406
    suite:
    - geometric_fig4
    commits:
    - 1e2d56d74705
    errors: 0
  planner.style={prox:0,pass:1,yield:0,group:0},planner.threads=1,planner=sogudiff_gated,run.seed=5:
    episodes: 4
    planned: 4
    label: sogudiff (pass=+1)
    config_hash: 1a25681b7c38
    suite:
    - geometric_fig4
    commits:
    - 1e2d56d74705
    errors: 0
  planner.style={prox:0,pass:0,yield:-1,group:0},planner.threads=1,planner=sogudiff_gated,run.seed=5:
    episodes: 4
    planned: 4
    label: sogudiff (yield=-1)
    config_hash: 18d51a7cbe0a
    suite:
    - geometric_fig4
    commits:
    - 1e2d56d74705
    errors: 0
  planner.style={prox:0,pass:0,yield:-0.5,group:0},planner.threads=1,planner=sogudiff_gated,run.seed=5:
    episodes: 4
    planned: 4
    label: sogudiff (yield=-0.5)
    config_hash: df0cf9bec766
    suite:
    - geometric_fig4
    commits:
    - 1e2d56d74705
    errors: 0
  planner.style={prox:0,pass:0,yield:0.5,group:0},planner.threads=1,planner=sogudiff_gated,run.seed=5:
    episodes: 4
    planned: 4
    label: sogudiff (yield=+0.5)
    config_hash: 6edbaf25243a
    suite:
    - geometric_fig4
    commits:
    - 1e2d56d74705
    errors: 0
  planner.style={prox:0,pass:0,yield:1,group:0},planner.threads=1,planner=sogudiff_gated,run.seed=5:
    episodes: 4
    planned: 4
    label: sogudiff (yield=+1)
    config_hash: cac0c6434664
    suite:
    - geometric_fig4
    commits:
    - 1e2d56d74705
    errors: 0
  planner.style={prox:0,pass:0,yield:0,group:-1},planner.threads=1,planner=sogudiff_gated,run.seed=5:
    episodes: 4
    planned: 4
    label: sogudiff (group=-1)
    config_hash: 022927f04b10
    suite:
    - geometric_fig4
    commits:
    - 1e2d56d74705
    errors: 0
  planner.style={prox:0,pass:0,yield:0,group:-0.5},planner.threads=1,planner=sogudiff_gated,run.seed=5:
    episodes: 4
    planned: 4
    label: sogudiff (group=-0.5)
    config_hash: 17fcd3d38977
    suite:
    - geometric_fig4
    commits:
    - 1e2d56d74705
    errors: 0
  planner.style={prox:0,pass:0,yield:0,group:0.5},planner.threads=1,planner=sogudiff_gated,run.seed=5:
    episodes: 4
    planned: 4
    label: sogudiff (group=+0.5)
    config_hash: eadf27c6b321
    suite:
    - geometric_fig4
    commits:
    - 1e2d56d74705
    errors: 0
  planner.style={prox:0,pass:0,yield:0,group:1},planner.threads=1,planner=sogudiff_gated,run.seed=5:
    episodes: 4
    planned: 4
    label: sogudiff (group=+1)
    config_hash: 65a02d48f6f3
    suite:
    - geometric_fig4
    commits:
    - 1e2d56d74705
    errors: 0
  planner.style={prox:0,pass:0,yield:0,group:0},planner.threads=1,planner=sogudiff_gated,run.seed=6:
    episodes: 4
    planned: 4
    label: sogudiff (neutral)
    config_hash: 8c4d646b850c
    suite:
    - geometric_fig4
    commits:
    - 1e2d56d74705
    errors: 0
  planner.style={prox:-1,pass:0,yield:0,group:0},planner.threads=1,planner=sogudiff_gated,run.seed=6:
    episodes: 4
    planned: 4
    label: sogudiff (prox=-1)
    config_hash: 7a57238bff0c
    suite:
    - geometric_fig4
    commits:
    - 1e2d56d74705
    errors: 0
  planner.style={prox:-0.5,pass:0,yield:0,group:0},planner.threads=1,planner=sogudiff_gated,run.seed=6:
    episodes: 4
    planned: 4
    label: sogudiff (prox=-0.5)
    config_hash: 5d4a8435de7c
    suite:
    - geometric_fig4
    commits:
    - 1e2d56d74705
    errors: 0
  planner.style={prox:0.5,pass:0,yield:0,group:0},planner.threads=1,planner=sogudiff_gated,run.seed=6:
    episodes: 4
    planned: 4
    label: sogudiff (prox=+0.5)
    config_hash: 02d6d4301b5b
    suite:
    - geometric_fig4
    commits:
    - 1e2d56d74705
    errors: 0
  planner.style={prox:1,pass:0,yield:0,group:0},planner.threads=1,planner=sogudiff_gated,run.seed=6:
    episodes: 4
    planned: 4
    label: sogudiff (prox=+1)
    config_hash: d7306aa68a92
    suite:
    - geometric_fig4
    commits:
    - 1e2d56d74705
    errors: 0
  planner.style={prox:0,pass:-1,yield:0,group:0},planner.threads=1,planner=sogudiff_gated,run.seed=6:
    episodes: 4
    planned: 4
    label: sogudiff (pass=-1)
    config_hash: 0982b6a83e47
    suite:
    - geometric_fig4
    commits:
    - 1e2d56d74705
    errors: 0
  planner.style={prox:0,pass:-0.5,yield:0,group:0},planner.threads=1,planner=sogudiff_gated,run.seed=6:
    episodes: 4
    planned: 4
    label: sogudiff (pass=-0.5)
    config_hash: e916b2cf4c44
    suite:
    - geometric_fig4
    commits:
    - 1e2d56d74705
    errors: 0
  planner.style={prox:0,pass:0.5,yield:0,group:0},planner.threads=1,planner=sogudiff_gated,run.seed=6:
    episodes: 4
    planned: 4
    label: sogudiff (pass=+0.5)
    config_hash: 6ee95d73fa98
    suite:
    - geometric_fig4
    commits:
    - 1e2d56d74705
    errors: 0
  planner.style={prox:0,pass:1,yield:0,group:0},planner.threads=1,planner=sogudiff_gated,run.seed=6:
    episodes: 4
    planned: 4
    label: sogudiff (pass=+1)
    config_hash: 0a54fc2e909b
    suite:
    - geometric_fig4
    commits:
    - 1e2d56d74705
    errors: 0
  planner.style={prox:0,pass:0,yield:-1,group:0},planner.threads=1,planner=sogudiff_gated,run.seed=6:
    episodes: 4
    planned: 4
    label: sogudiff (yield=-1)
    config_hash: 12e3a7e306b2
    suite:
    - geometric_fig4
    commits:
    - 1e2d56d74705
    errors: 0
  planner.style={prox:0,pass:0,yield:-0.5,group:0},planner.threads=1,planner=sogudiff_gated,run.seed=6:
    episodes: 4
    planned: 4
    label: sogudiff (yield=-0.5)
    config_hash: 3f2168fb7844
    suite:
    - geometric_fig4
    commits:
    - 1e2d56d74705
    errors: 0
  planner.style={prox:0,pass:0,yield:0.5,group:0},planner.threads=1,planner=sogudiff_gated,run.seed=6:
    episodes: 4
    planned: 4
    label: sogudiff (yield=+0.5)
    config_hash: 439f504e5908
    suite:
    - geometric_fig4
    commits:
    - 1e2d56d74705
    errors: 0
  planner.style={prox:0,pass:0,yield:1,group:0},planner.threads=1,planner=sogudiff_gated,run.seed=6:
    episodes: 4
    planned: 4
    label: sogudiff (yield=+1)
    config_hash: f3aca52bc5e9
    suite:
    - geometric_fig4
    commits:
    - 1e2d56d74705
    errors: 0
  planner.style={prox:0,pass:0,yield:0,group:-1},planner.threads=1,planner=sogudiff_gated,run.seed=6:
    episodes: 4
    planned: 4
    label: sogudiff (group=-1)
    config_hash: 8eeb4ba90b8b
    suite:
    - geometric_fig4
    commits:
    - 1e2d56d74705
    errors: 0
  planner.style={prox:0,pass:0,yield:0,group:-0.5},planner.threads=1,planner=sogudiff_gated,run.seed=6:
    episodes: 4
    planned: 4
    label: sogudiff (group=-0.5)
    config_hash: 4b8c640e5180
    suite:
    - geometric_fig4
    commits:
    - 1e2d56d74705
    errors: 0
  planner.style={prox:0,pass:0,yield:0,group:0.5},planner.threads=1,planner=sogudiff_gated,run.seed=6:
    episodes: 4
    planned: 4
    label: sogudiff (group=+0.5)
    config_hash: e273ae013e3c
    suite:
    - geometric_fig4
    commits:
    - 1e2d56d74705
    errors: 0
  planner.style={prox:0,pass:0,yield:0,group:1},planner.threads=1,planner=sogudiff_gated,run.seed=6:
    episodes: 4
    planned: 4
    label: sogudiff (group=+1)
    config_hash: e18d987d4afa
    suite:
    - geometric_fig4
    commits:
    - 1e2d56d74705
    errors: 0
  planner.style={prox:0,pass:0,yield:0,group:0},planner.threads=1,planner=sogudiff_gated,run.seed=7:
    episodes: 4
    planned: 4
    label: sogudiff (neutral)
    config_hash: d3444bdb1fa1
    suite:
    - geometric_fig4
    commits:
    - 1e2d56d74705
    errors: 0
  planner.style={prox:-1,pass:0,yield:0,group:0},planner.threads=1,planner=sogudiff_gated,run.seed=7:
    episodes: 4
    planned: 4
    label: sogudiff (prox=-1)
    config_hash: 5ab03c81d47a
    suite:
    - geometric_fig4
    commits:
    - 1e2d56d74705
    errors: 0
  planner.style={prox:-0.5,pass:0,yield:0,group:0},planner.threads=1,planner=sogudiff_gated,run.seed=7:
    episodes: 4
    planned: 4
    label: sogudiff (prox=-0.5)
    config_hash: 875a57ffa271
    suite:
    - geometric_fig4
    commits:
    - 1e2d56d74705
    errors: 0
  planner.style={prox:0.5,pass:0,yield:0,group:0},planner.threads=1,planner=sogudiff_gated,run.seed=7:
    episodes: 4
    planned: 4
    label: sogudiff (prox=+0.5)
    config_hash: 543438826b50
    suite:
    - geometric_fig4
    commits:
    - 1e2d56d74705
    errors: 0
  planner.style={prox:1,pass:0,yield:0,group:0},planner.threads=1,planner=sogudiff_gated,run.seed=7:
    episodes: 4
    planned: 4
    label: sogudiff (prox=+1)
    config_hash: 0658c98b6436
    suite:
    - geometric_fig4
    commits:
    - 1e2d56d74705
    errors: 0
  planner.style={prox:0,pass:-1,yield:0,group:0},planner.threads=1,planner=sogudiff_gated,run.seed=7:
    episodes: 4
    planned: 4
    label: sogudiff (pass=-1)
    config_hash: ee0111b45ea4
    suite:
    - geometric_fig4
    commits:
    - 1e2d56d74705
    errors: 0
  planner.style={prox:0,pass:-0.5,yield:0,group:0},planner.threads=1,planner=sogudiff_gated,run.seed=7:
    episodes: 4
    planned: 4
    label: sogudiff (pass=-0.5)
    config_hash: a4b47f6afc86
    suite:
    - geometric_fig4
    commits:
    - 1e2d56d74705
    errors: 0
  planner.style={prox:0,pass:0.5,yield:0,group:0},planner.threads=1,planner=sogudiff_gated,run.seed=7:
    episodes: 4
    planned: 4
    label: sogudiff (pass=+0.5)
    config_hash: 8ef9f894483d
    suite:
    - geometric_fig4
    commits:
    - 1e2d56d74705
    errors: 0
  planner.style={prox:0,pass:1,yield:0,group:0},planner.threads=1,planner=sogudiff_gated,run.seed=7:
    episodes: 4
    planned: 4
    label: sogudiff (pass=+1)
    config_hash: ee64be7e5981
    suite:
    - geometric_fig4
    commits:
    - 1e2d56d74705
    errors: 0
  planner.style={prox:0,pass:0,yield:-1,group:0},planner.threads=1,planner=sogudiff_gated,run.seed=7:
    episodes: 4
    planned: 4
    label: sogudiff (yield=-1)
    config_hash: d8cca343ca6a
    suite:
    - geometric_fig4
    commits:
    - 1e2d56d74705
    errors: 0
  planner.style={prox:0,pass:0,yield:-0.5,group:0},planner.threads=1,planner=sogudiff_gated,run.seed=7:
    episodes: 4
    planned: 4
    label: sogudiff (yield=-0.5)
    config_hash: 510095b0732c
    suite:
    - geometric_fig4
    commits:
    - 1e2d56d74705
    errors: 0
  planner.style={prox:0,pass:0,yield:0.5,group:0},planner.threads=1,planner=sogudiff_gated,run.seed=7:
    episodes: 4
    planned: 4
    label: sogudiff (yield=+0.5)
    config_hash: 0da5fe2a3186
    suite:
    - geometric_fig4
    commits:
    - 1e2d56d74705
    errors: 0
  planner.style={prox:0,pass:0,yield:1,group:0},planner.threads=1,planner=sogudiff_gated,run.seed=7:
    episodes: 4
    planned: 4
    label: sogudiff (yield=+1)
    config_hash: 554301e013c4
    suite:
    - geometric_fig4
    commits:
    - 1e2d56d74705
    errors: 0
  planner.style={prox:0,pass:0,yield:0,group:-1},planner.threads=1,planner=sogudiff_gated,run.seed=7:
    episodes: 4
    planned: 4
    label: sogudiff (group=-1)
    config_hash: fe051b0a1b23
    suite:
    - geometric_fig4
    commits:
    - 1e2d56d74705
    errors: 0
  planner.style={prox:0,pass:0,yield:0,group:-0.5},planner.threads=1,planner=sogudiff_gated,run.seed=7:
    episodes: 4
    planned: 4
    label: sogudiff (group=-0.5)
    config_hash: 2aae181c4881
    suite:
    - geometric_fig4
    commits:
    - 1e2d56d74705
    errors: 0
  planner.style={prox:0,pass:0,yield:0,group:0.5},planner.threads=1,planner=sogudiff_gated,run.seed=7:
    episodes: 4
    planned: 4
    label: sogudiff (group=+0.5)
    config_hash: 1894df12232b
    suite:
    - geometric_fig4
    commits:
    - 1e2d56d74705
    errors: 0
  planner.style={prox:0,pass:0,yield:0,group:1},planner.threads=1,planner=sogudiff_gated,run.seed=7:
    episodes: 4
    planned: 4
    label: sogudiff (group=+1)
    config_hash: 6961404e5c35
    suite:
    - geometric_fig4
    commits:
    - 1e2d56d74705
    errors: 0
  planner.style={prox:0,pass:0,yield:0,group:0},planner.threads=1,planner=sogudiff_gated,run.seed=8:
    episodes: 4
    planned: 4
    label: sogudiff (neutral)
    config_hash: 73a314758e0d
    suite:
    - geometric_fig4
    commits:
    - 1e2d56d74705
    errors: 0
  planner.style={prox:-1,pass:0,yield:0,group:0},planner.threads=1,planner=sogudiff_gated,run.seed=8:
    episodes: 4
    planned: 4
    label: sogudiff (prox=-1)
    config_hash: c83180418fca
    suite:
    - geometric_fig4
    commits:
    - 1e2d56d74705
    errors: 0
  planner.style={prox:-0.5,pass:0,yield:0,group:0},planner.threads=1,planner=sogudiff_gated,run.seed=8:
    episodes: 4
    planned: 4
    label: sogudiff (prox=-0.5)
    config_hash: 71760164ac65
    suite:
    - geometric_fig4
    commits:
    - 1e2d56d74705
    errors: 0
  planner.style={prox:0.5,pass:0,yield:0,group:0},planner.threads=1,planner=sogudiff_gated,run.seed=8:
    episodes: 4
    planned: 4
    label: sogudiff (prox=+0.5)
    config_hash: cb1c8f3dc382
    suite:
    - geometric_fig4
    commits:
    - 1e2d56d74705
    errors: 0
  planner.style={prox:1,pass:0,yield:0,group:0},planner.threads=1,planner=sogudiff_gated,run.seed=8:
    episodes: 4
    planned: 4
    label: sogudiff (prox=+1)
    config_hash: 8c5f5da9d3a5
    suite:
    - geometric_fig4
    commits:
    - 1e2d56d74705
    errors: 0
  planner.style={prox:0,pass:-1,yield:0,group:0},planner.threads=1,planner=sogudiff_gated,run.seed=8:
    episodes: 4
    planned: 4
    label: sogudiff (pass=-1)
    config_hash: 1c9b6b08261b
    suite:
    - geometric_fig4
    commits:
    - 1e2d56d74705
    errors: 0
  planner.style={prox:0,pass:-0.5,yield:0,group:0},planner.threads=1,planner=sogudiff_gated,run.seed=8:
    episodes: 4
    planned: 4
    label: sogudiff (pass=-0.5)
    config_hash: 21ac91b142c3
    suite:
    - geometric_fig4
    commits:
    - 1e2d56d74705
    errors: 0
  planner.style={prox:0,pass:0.5,yield:0,group:0},planner.threads=1,planner=sogudiff_gated,run.seed=8:
    episodes: 4
    planned: 4
    label: sogudiff (pass=+0.5)
    config_hash: c1749df37460
    suite:
    - geometric_fig4
    commits:
    - 1e2d56d74705
    errors: 0
  planner.style={prox:0,pass:1,yield:0,group:0},planner.threads=1,planner=sogudiff_gated,run.seed=8:
    episodes: 4
    planned: 4
    label: sogudiff (pass=+1)
    config_hash: 6b98692757d1
    suite:
    - geometric_fig4
    commits:
    - 1e2d56d74705
    errors: 0
  planner.style={prox:0,pass:0,yield:-1,group:0},planner.threads=1,planner=sogudiff_gated,run.seed=8:
    episodes: 4
    planned: 4
    label: sogudiff (yield=-1)
    config_hash: 25c671ce5279
    suite:
    - geometric_fig4
    commits:
    - 1e2d56d74705
    errors: 0
  planner.style={prox:0,pass:0,yield:-0.5,group:0},planner.threads=1,planner=sogudiff_gated,run.seed=8:
    episodes: 4
    planned: 4
    label: sogudiff (yield=-0.5)
    config_hash: 6c4608022262
    suite:
    - geometric_fig4
    commits:
    - 1e2d56d74705
    errors: 0
  planner.style={prox:0,pass:0,yield:0.5,group:0},planner.threads=1,planner=sogudiff_gated,run.seed=8:
    episodes: 4
    planned: 4
    label: sogudiff (yield=+0.5)
    config_hash: 7f67b8ecb3e8
    suite:
    - geometric_fig4
    commits:
    - 1e2d56d74705
    errors: 0
  planner.style={prox:0,pass:0,yield:1,group:0},planner.threads=1,planner=sogudiff_gated,run.seed=8:
    episodes: 4
    planned: 4
    label: sogudiff (yield=+1)
    config_hash: 4eed29ffa925
    suite:
    - geometric_fig4
    commits:
    - 1e2d56d74705
    errors: 0
  planner.style={prox:0,pass:0,yield:0,group:-1},planner.threads=1,planner=sogudiff_gated,run.seed=8:
    episodes: 4
    planned: 4
    label: sogudiff (group=-1)
    config_hash: e43b5fed5574
    suite:
    - geometric_fig4
    commits:
    - 1e2d56d74705
    errors: 0
  planner.style={prox:0,pass:0,yield:0,group:-0.5},planner.threads=1,planner=sogudiff_gated,run.seed=8:
    episodes: 4
    planned: 4
    label: sogudiff (group=-0.5)
    config_hash: 0241a0ce08ee
    suite:
    - geometric_fig4
    commits:
    - 1e2d56d74705
    errors: 0
  planner.style={prox:0,pass:0,yield:0,group:0.5},planner.threads=1,planner=sogudiff_gated,run.seed=8:
    episodes: 4
    planned: 4
    label: sogudiff (group=+0.5)
    config_hash: 11e8392a6e28
    suite:
    - geometric_fig4
    commits:
    - 1e2d56d74705
    errors: 0
  planner.style={prox:0,pass:0,yield:0,group:1},planner.threads=1,planner=sogudiff_gated,run.seed=8:
    episodes: 4
    planned: 4
    label: sogudiff (group=+1)
    config_hash: 9b3781cefb92
    suite:
    - geometric_fig4
    commits:
    - 1e2d56d74705
    errors: 0
  planner.style={prox:0,pass:0,yield:0,group:0},planner.threads=1,planner=sogudiff_gated,run.seed=9:
    episodes: 4
    planned: 4
    label: sogudiff (neutral)
    config_hash: c5b1198e1ae0
    suite:
    - geometric_fig4
    commits:
    - 1e2d56d74705
    errors: 0
  planner.style={prox:-1,pass:0,yield:0,group:0},planner.threads=1,planner=sogudiff_gated,run.seed=9:
    episodes: 4
    planned: 4
    label: sogudiff (prox=-1)
    config_hash: d543a4d4e282
    suite:
    - geometric_fig4
    commits:
    - 1e2d56d74705
    errors: 0
  planner.style={prox:-0.5,pass:0,yield:0,group:0},planner.threads=1,planner=sogudiff_gated,run.seed=9:
    episodes: 4
    planned: 4
    label: sogudiff (prox=-0.5)
    config_hash: 2bcfc958cbd1
    suite:
    - geometric_fig4
    commits:
    - 1e2d56d74705
    errors: 0
  planner.style={prox:0.5,pass:0,yield:0,group:0},planner.threads=1,planner=sogudiff_gated,run.seed=9:
    episodes: 4
    planned: 4
    label: sogudiff (prox=+0.5)
    config_hash: 4ade5b00efc8
    suite:
    - geometric_fig4
    commits:
    - 1e2d56d74705
    errors: 0
  planner.style={prox:1,pass:0,yield:0,group:0},planner.threads=1,planner=sogudiff_gated,run.seed=9:
    episodes: 4
    planned: 4
    label: sogudiff (prox=+1)
    config_hash: 2c41c254d4a7
    suite:
    - geometric_fig4
    commits:
    - 1e2d56d74705
    errors: 0
  planner.style={prox:0,pass:-1,yield:0,group:0},planner.threads=1,planner=sogudiff_gated,run.seed=9:
    episodes: 4
    planned: 4
    label: sogudiff (pass=-1)
    config_hash: b2f9ce3929f1
    suite:
    - geometric_fig4
    commits:
    - 1e2d56d74705
    errors: 0
  planner.style={prox:0,pass:-0.5,yield:0,group:0},planner.threads=1,planner=sogudiff_gated,run.seed=9:
    episodes: 4
    planned: 4
    label: sogudiff (pass=-0.5)
    config_hash: 47777fc6102e
    suite:
    - geometric_fig4
    commits:
    - 1e2d56d74705
    errors: 0
  planner.style={prox:0,pass:0.5,yield:0,group:0},planner.threads=1,planner=sogudiff_gated,run.seed=9:
    episodes: 4
    planned: 4
    label: sogudiff (pass=+0.5)
    config_hash: 8016a5f7a024
    suite:
    - geometric_fig4
    commits:
    - 1e2d56d74705
    errors: 0
  planner.style={prox:0,pass:1,yield:0,group:0},planner.threads=1,planner=sogudiff_gated,run.seed=9:
    episodes: 4
    planned: 4
    label: sogudiff (pass=+1)
    config_hash: 202df3c1add5
    suite:
    - geometric_fig4
    commits:
    - 1e2d56d74705
    errors: 0
  planner.style={prox:0,pass:0,yield:-1,group:0},planner.threads=1,planner=sogudiff_gated,run.seed=9:
    episodes: 4
    planned: 4
    label: sogudiff (yield=-1)
    config_hash: 78bce663a3bb
    suite:
    - geometric_fig4
    commits:
    - 1e2d56d74705
    errors: 0
  planner.style={prox:0,pass:0,yield:-0.5,group:0},planner.threads=1,planner=sogudiff_gated,run.seed=9:
    episodes: 4
    planned: 4
    label: sogudiff (yield=-0.5)
    config_hash: 30c87fe32b95
    suite:
    - geometric_fig4
    commits:
    - 1e2d56d74705
    errors: 0
  planner.style={prox:0,pass:0,yield:0.5,group:0},planner.threads=1,planner=sogudiff_gated,run.seed=9:
    episodes: 4
    planned: 4
    label: sogudiff (yield=+0.5)
    config_hash: e579aa513bfe
    suite:
    - geometric_fig4
    commits:
    - 1e2d56d74705
    errors: 0
  planner.style={prox:0,pass:0,yield:1,group:0},planner.threads=1,planner=sogudiff_gated,run.seed=9:
    episodes: 4
    planned: 4
    label: sogudiff (yield=+1)
    config_hash: fb2ef8e9e276
    suite:
    - geometric_fig4
    commits:
    - 1e2d56d74705
    errors: 0
  planner.style={prox:0,pass:0,yield:0,group:-1},planner.threads=1,planner=sogudiff_gated,run.seed=9:
    episodes: 4
    planned: 4
    label: sogudiff (group=-1)
    config_hash: cde731e04a7a
    suite:
    - geometric_fig4
    commits:
    - 1e2d56d74705
    errors: 0
  planner.style={prox:0,pass:0,yield:0,group:-0.5},planner.threads=1,planner=sogudiff_gated,run.seed=9:
    episodes: 4
    planned: 4
    label: sogudiff (group=-0.5)
    config_hash: 55d9eab9b198
    suite:
    - geometric_fig4
    commits:
    - 1e2d56d74705
    errors: 0
  planner.style={prox:0,pass:0,yield:0,group:0.5},planner.threads=1,planner=sogudiff_gated,run.seed=9:
    episodes: 4
    planned: 4
    label: sogudiff (group=+0.5)
    config_hash: ab21ea2686aa
    suite:
    - geometric_fig4
    commits:
    - 1e2d56d74705
    errors: 0
  planner.style={prox:0,pass:0,yield:0,group:1},planner.threads=1,planner=sogudiff_gated,run.seed=9:
    episodes: 4
    planned: 4
    label: sogudiff (group=+1)
    config_hash: 06cb730b4d07
    suite:
    - geometric_fig4
    commits:
    - 1e2d56d74705
    errors: 0
sessions:
- started: '2026-12-18T17:31:04+00:00'
  commit: 1e2d56d74705
  machine:
    cpu: AMD EPYC
    cores: 2
    isa:
    - avx2
    python: 3.11.7
    torch: 2.13.0+cpu
    numpy: 2.4.6
  wall_time_s: 777.5
  episodes_added: 680
