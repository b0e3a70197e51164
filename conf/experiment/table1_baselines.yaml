# @package _global_
# Table I (baselines part): every available planner on the 500 random_crowd scenes.
#   python -m bench.evaluate -m experiment=table1_baselines hydra/launcher=joblib
defaults:
  - override /suite: random_crowd
name: table1_baselines
hydra:
  sweeper:
    params:
      planner: sfm,orca,cadrl,lstm_rl,sarl,rgl,sicnav,sicnav_nonreactive,sicnav_np,mpc_cvmm,dsrnn,height,navistar
