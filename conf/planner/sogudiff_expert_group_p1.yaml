# Table IV: the online expert at group +1.
defaults:
  - sogudiff_expert
  - _self_
style: {prox: 0.0, pass: 0.0, yield: 0.0, group: 1.0}
