# @package _global_
# Fig. 3: closed-loop trajectory distributions of the composed styles (and neutral) over 10 seeds on
# four representative geometric scenes.
#   python -m bench.evaluate -m experiment=fig_compose hydra/launcher=joblib
defaults:
  - override /planner: sogudiff
  - override /suite: geometric_fig4
name: fig_compose
figure: compose
run:
  save_logs: true
hydra:
  sweeper:
    params:
      run.seed: range(0,10)
      planner.style: "{prox:0,pass:0,yield:0,group:0},{prox:-1,pass:0,yield:0,group:1},{prox:0,pass:1,yield:1,group:0},{prox:1,pass:-1,yield:-1,group:0},{prox:0,pass:-1,yield:1,group:-1},{prox:1,pass:1,yield:1,group:1},{prox:-1,pass:-1,yield:-1,group:-1}"
