# @package _global_
defaults:
  - override /planner: sicnav_np
