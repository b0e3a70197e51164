# @package _global_
# online expert, prox -1 (Table IV)
defaults:
  - override /planner: sogudiff_expert
planner:
  style: {prox: -1.0, pass: 0.0, yield: 0.0, group: 0.0}
