# @package _global_
# Table IV: joint vs per-axis guidance and training, total guidance weight 1/3/10, the online
# expert, and no projection, on the geometric suite (subset by default; suite=geometric for 500).
# Each row is a planner config (conf/planner/sogudiff_*.yaml) that states how it differs from sogudiff.yaml.
#   python -m bench.evaluate -m experiment=table4_ablations hydra/launcher=joblib
defaults:
  - override /suite: geometric_100
name: table4_ablations
hydra:
  sweeper:
    params:
      planner: sogudiff_joint_guidance,sogudiff_joint_train,sogudiff_joint_train_per_axis,sogudiff_yield_w1,sogudiff_yield_w3,sogudiff_yield_w10,sogudiff_expert_prox_m1,sogudiff_expert_pass_m1,sogudiff_expert_group_p1,sogudiff_no_projection
