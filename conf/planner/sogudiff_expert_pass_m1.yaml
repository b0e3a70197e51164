# Table IV: the online expert at pass -1.
defaults:
  - sogudiff_expert
  - _self_
style: {prox: 0.0, pass: -1.0, yield: 0.0, group: 0.0}
