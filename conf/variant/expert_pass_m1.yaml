# @package _global_
# online expert, pass -1 (Table IV)
defaults:
  - override /planner: sogudiff_expert
planner:
  style: {prox: 0.0, pass: -1.0, yield: 0.0, group: 0.0}
