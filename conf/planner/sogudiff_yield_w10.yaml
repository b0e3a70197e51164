# @package _global_
# Table IV: yield +1 with total guidance weight 10 (normalised over the active axis; sogudiff.yaml: 5).
defaults:
  - sogudiff@planner
  - _self_
planner:
  style: {prox: 0.0, pass: 0.0, yield: 1.0, group: 0.0}
  style_weight: 10.0
label: sogudiff (yield=+1, sum w=10)
