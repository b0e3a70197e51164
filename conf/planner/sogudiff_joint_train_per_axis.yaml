# @package _global_
# Table IV: the joint-label checkpoint of sogudiff_joint_train.yaml (group +1) with per-axis guidance.
defaults:
  - sogudiff_joint_train
  - _self_
planner:
  guidance_mode: per_axis
label: sogudiff joint-train (group=+1, per-axis guidance)
