# @package _global_
# Table III: the paper's six composed styles [prox, pass, yield, group] on the geometric suite.
#   python -m bench.evaluate -m experiment=table3_composition hydra/launcher=joblib
defaults:
  - override /planner: sogudiff
  - override /suite: geometric_100
name: table3_composition
hydra:
  sweeper:
    params:
      planner.style: "{prox:-1,pass:0,yield:0,group:1},{prox:0,pass:1,yield:1,group:0},{prox:1,pass:-1,yield:-1,group:0},{prox:0,pass:-1,yield:1,group:-1},{prox:1,pass:1,yield:1,group:1},{prox:-1,pass:-1,yield:-1,group:-1}"
