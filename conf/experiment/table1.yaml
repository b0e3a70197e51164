# @package _global_
# Table I: SoGuDiff (neutral) and every available baseline on the 500 random_crowd scenes.
#   python -m bench.evaluate -m experiment=table1 hydra/launcher=joblib
defaults:
  - override /suite: random_crowd
name: table1
hydra:
  sweeper:
    params:
      planner: sogudiff,sfm,orca,cadrl,lstm_rl,sarl,rgl,sicnav,sicnav_nonreactive,sicnav_np,mpc_cvmm,dsrnn,height,navistar
