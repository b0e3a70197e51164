# @package _global_
# Table IV: group +1 with the checkpoint trained on joint style labels, joint guidance.
# (The checkpoint is named by its path in the repository, as in the shipped results' configs.)
defaults:
  - sogudiff@planner
  - _self_
planner:
  checkpoint: planners/sogudiff/checkpoints/sogudiff_joint.pt
  style: {prox: 0.0, pass: 0.0, yield: 0.0, group: 1.0}
  guidance_mode: joint
label: sogudiff joint-train (group=+1, joint guidance)
