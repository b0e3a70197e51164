# @package _global_
# Table IV: joint vs per-axis guidance and training, total guidance weight 1/3/10, the online
# expert, and no projection, on the geometric suite (subset by default; suite=geometric for 500).
#   python -m bench.evaluate -m experiment=table4_ablations hydra/launcher=joblib
defaults:
  - override /suite: geometric_100
name: table4_ablations
hydra:
  sweeper:
    params:
      +variant: joint_guidance_m1x4,jointtrain_group_p1_joint,jointtrain_group_p1_peraxis,yield_p1_w1,yield_p1_w3,yield_p1_w10,expert_prox_m1,expert_pass_m1,expert_group_p1,no_projection
