# @package _global_
# [-1]^4 composed, single-axis training, joint guidance (Table IV)
defaults:
  - override /planner: sogudiff
planner:
  style: {prox: -1.0, pass: -1.0, yield: -1.0, group: -1.0}
  guidance_mode: joint
label: sogudiff ([-1]^4, joint guidance)
