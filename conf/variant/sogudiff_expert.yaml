# @package _global_
defaults:
  - override /planner: sogudiff_expert
