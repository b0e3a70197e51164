# @package _global_
# Fig. 4: TTG vs PSI on random_crowd, SoGuDiff's prox axis swept from -1 to 1 in steps of 0.25,
# against the fixed baselines (points).
#   python -m bench.evaluate -m experiment=pareto_prox hydra/launcher=joblib
defaults:
  - override /suite: random_crowd
name: pareto_prox
hydra:
  sweeper:
    params:
      +variant: sogudiff_prox_m100,sogudiff_prox_m075,sogudiff_prox_m050,sogudiff_prox_m025,sogudiff_prox_p000,sogudiff_prox_p025,sogudiff_prox_p050,sogudiff_prox_p075,sogudiff_prox_p100,sfm,orca,cadrl,lstm_rl,sarl,rgl,sicnav,sicnav_nonreactive,sicnav_np,mpc_cvmm
