# @package _global_
# Table II: each style axis over -1, -0.5, +0.5, +1 plus neutral, on the geometric suite.
# Default: the stratified 100-scene subset (fits this machine); the paper's 500: suite=geometric.
#   python -m bench.evaluate -m experiment=table2_single_axis hydra/launcher=joblib
defaults:
  - override /planner: sogudiff
  - override /suite: geometric_100
name: table2_single_axis
hydra:
  sweeper:
    params:
      planner.style: "{prox:0,pass:0,yield:0,group:0},{prox:-1,pass:0,yield:0,group:0},{prox:-0.5,pass:0,yield:0,group:0},{prox:0.5,pass:0,yield:0,group:0},{prox:1,pass:0,yield:0,group:0},{prox:0,pass:-1,yield:0,group:0},{prox:0,pass:-0.5,yield:0,group:0},{prox:0,pass:0.5,yield:0,group:0},{prox:0,pass:1,yield:0,group:0},{prox:0,pass:0,yield:-1,group:0},{prox:0,pass:0,yield:-0.5,group:0},{prox:0,pass:0,yield:0.5,group:0},{prox:0,pass:0,yield:1,group:0},{prox:0,pass:0,yield:0,group:-1},{prox:0,pass:0,yield:0,group:-0.5},{prox:0,pass:0,yield:0,group:0.5},{prox:0,pass:0,yield:0,group:1}"
