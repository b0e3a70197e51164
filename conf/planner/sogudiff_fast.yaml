# SoGuDiff with the fast sampler: the paper's planner (sogudiff.yaml) with 10 DPM-Solver++ 2M steps instead of
# 20 DDIM steps, on the matched grid (the first step reads the noise at the paper sampler's first timestep, 95;
# planners/sogudiff/model/diffusion.py). Same checkpoint, guidance, selector and projection; about half the
# sampler's cost. Its closed-loop equivalence to the paper sampler on geometric_100 is in docs/performance.md;
# the reference tables use the paper sampler.
defaults:
  - sogudiff
  - _self_
solver: dpmpp_2m
timestep_spacing: matched
ddim_steps: 10
