# Table IV: the online expert at prox -1.
defaults:
  - sogudiff_expert
  - _self_
style: {prox: -1.0, pass: 0.0, yield: 0.0, group: 0.0}
