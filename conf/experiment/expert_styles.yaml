# @package _global_
# Issue "SoGuDiff social cost, sampling expert": the online expert on the geometric suite at
# prox -1/0/+1 and pass -1/+1 (the paper's online-expert ablation rows, Table IV).
#   python -m bench.evaluate -m experiment=expert_styles hydra/launcher=joblib
#   python -m bench.evaluate -m experiment=expert_styles suite=geometric_100 hydra/launcher=joblib   # subset
defaults:
  - override /planner: sogudiff_expert
  - override /suite: geometric
name: expert_styles
run:
  save_logs: true
hydra:
  sweeper:
    params:
      planner.style: "{prox:0,pass:0,yield:0,group:0},{prox:-1,pass:0,yield:0,group:0},{prox:1,pass:0,yield:0,group:0},{prox:0,pass:-1,yield:0,group:0},{prox:0,pass:1,yield:0,group:0}"
