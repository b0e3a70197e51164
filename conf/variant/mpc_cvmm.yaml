# @package _global_
defaults:
  - override /planner: mpc_cvmm
