# @package _global_
defaults:
  - override /planner: cadrl
