# @package _global_
defaults:
  - override /planner: sogudiff
planner:
  style: {prox: -1.0, pass: 0.0, yield: 0.0, group: 0.0}
