# @package _global_
# Fig. 4: TTG vs PSI on random_crowd, SoGuDiff's prox axis swept from -1 to 1 in steps of 0.25,
# against the fixed baselines (points).  One multirun of two sweeps (hydra/sweeper=union,
# hydra_plugins/sogudiff_bench_sweeper): the prox grid, then the baselines of Table I.
#   python -m bench.evaluate -m experiment=pareto_prox hydra/launcher=joblib
defaults:
  - override /suite: random_crowd
  - override /hydra/sweeper: union
name: pareto_prox
hydra:
  sweeper:
    union:
      - planner: sogudiff
        planner.style.prox: -1.0,-0.75,-0.5,-0.25,0.0,0.25,0.5,0.75,1.0
      - planner: sfm,orca,cadrl,lstm_rl,sarl,rgl,sicnav,sicnav_nonreactive,sicnav_np,mpc_cvmm
