# @package _global_
# Table IV: neutral style without the feasibility projection (the selected sample is followed as it is).
defaults:
  - sogudiff@planner
  - _self_
planner:
  use_projection: false
label: sogudiff (neutral, no projection)
