# @package _global_
# group +1, joint-label training, joint guidance (Table IV)
defaults:
  - override /planner: sogudiff
planner:
  checkpoint: planners/sogudiff/checkpoints/sogudiff_joint.pt
  style: {prox: 0.0, pass: 0.0, yield: 0.0, group: 1.0}
  guidance_mode: joint
label: sogudiff joint-train (group=+1, joint guidance)
