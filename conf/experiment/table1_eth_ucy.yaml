# @package _global_
# Table I's planners on the 500 recorded-crowd episodes (ETH and UCY), both modes: replay (the recorded
# people, non-reactive) and orca_seeded (ORCA agents started from the recording); per-scene rows come from
# the report's per-category table (category = scene).
#   python -m bench.evaluate -m experiment=table1_eth_ucy hydra/launcher=joblib
defaults:
  - override /suite: eth_ucy
name: table1_eth_ucy
hydra:
  sweeper:
    params:
      suite.mode: replay,orca_seeded
      planner: sogudiff,sfm,orca,cadrl,lstm_rl,sarl,rgl,sicnav,sicnav_nonreactive,sicnav_np,mpc_cvmm,dsrnn,height,navistar
