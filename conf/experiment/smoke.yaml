# @package _global_
# A few episodes of every available planner (CI smoke test).
#   python -m bench.evaluate -m experiment=smoke
defaults:
  - override /suite: random_crowd
name: smoke
suite:
  stop: 3
run:
  progress: false
hydra:
  sweeper:
    params:
      planner: sogudiff,sogudiff_expert,sfm,orca,cadrl,lstm_rl,sarl,rgl,sicnav,sicnav_nonreactive,sicnav_np,mpc_cvmm,dsrnn,height,navistar,straight
