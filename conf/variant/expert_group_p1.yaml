# @package _global_
# online expert, group +1 (Table IV)
defaults:
  - override /planner: sogudiff_expert
planner:
  style: {prox: 0.0, pass: 0.0, yield: 0.0, group: 1.0}
