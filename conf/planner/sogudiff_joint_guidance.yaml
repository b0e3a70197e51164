# @package _global_
# Table IV: the composed style [-1]^4 of the single-axis checkpoint sampled with joint guidance (one
# conditioning for all four axes) instead of per-axis guidance.  Global package: the file also sets the
# rows' display label.
defaults:
  - sogudiff@planner
  - _self_
planner:
  style: {prox: -1.0, pass: -1.0, yield: -1.0, group: -1.0}
  guidance_mode: joint
label: sogudiff ([-1]^4, joint guidance)
