# @package _global_
defaults:
  - override /planner: rgl
