# @package _global_
# neutral style without the feasibility projection (Table IV)
defaults:
  - override /planner: sogudiff
planner:
  use_projection: false
label: sogudiff (neutral, no projection)
