# @package _global_
# Fig. 5: closed-loop trajectory distributions over 10 seeds on four representative geometric scenes,
# one panel per style axis (dark -1 .. light +1).  Figures: bench.figures (called after the sweep).
#   python -m bench.evaluate -m experiment=fig_sweep hydra/launcher=joblib
defaults:
  - override /planner: sogudiff
  - override /suite: geometric_fig4
name: fig_sweep
figure: sweep
run:
  save_logs: true
hydra:
  sweeper:
    params:
      run.seed: range(0,10)
      planner.style: "{prox:0,pass:0,yield:0,group:0},{prox:-1,pass:0,yield:0,group:0},{prox:-0.5,pass:0,yield:0,group:0},{prox:0.5,pass:0,yield:0,group:0},{prox:1,pass:0,yield:0,group:0},{prox:0,pass:-1,yield:0,group:0},{prox:0,pass:-0.5,yield:0,group:0},{prox:0,pass:0.5,yield:0,group:0},{prox:0,pass:1,yield:0,group:0},{prox:0,pass:0,yield:-1,group:0},{prox:0,pass:0,yield:-0.5,group:0},{prox:0,pass:0,yield:0.5,group:0},{prox:0,pass:0,yield:1,group:0},{prox:0,pass:0,yield:0,group:-1},{prox:0,pass:0,yield:0,group:-0.5},{prox:0,pass:0,yield:0,group:0.5},{prox:0,pass:0,yield:0,group:1}"
