# @package _global_
defaults:
  - override /planner: sfm
