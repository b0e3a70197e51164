# @package _global_
defaults:
  - override /planner: lstm_rl
