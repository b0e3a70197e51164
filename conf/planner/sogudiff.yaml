# SoGuDiff (paper Sec. IV): guided diffusion sampling -> selector -> feasibility projection.
_target_: planners.sogudiff.planner.SoGuDiffPlanner
checkpoint: null            # null: the shipped default; a shipped name (pass, joint: checkpoints/sogudiff_<name>.pt); or a path
style: {prox: 0.0, pass: 0.0, yield: 0.0, group: 0.0}
style_weight: 5.0           # w (one value, or four per-axis values); normalised over the active axes
scene_weight: 1.0           # w_s
guidance_mode: per_axis     # per_axis (eq. 2, 6 variants) | joint (3 variants)
normalize_weights: true     # the paper's --w_normalize
num_samples: 5              # N candidates
ddim_steps: 20
use_projection: true        # false: the "no projection" ablation
threads: 2
backend: fused              # fused (default CPU runtime) | bf16 (act_batch: compiled bfloat16 for batches >= 4; needs a C++ compiler) | onnx | torch
seed: 0
retry_candidates: 0        # after a rejected projection, project up to this many other candidates before a controlled stop (0: the paper)
# evasive_stop (default false, the paper): after a rejected projection, project a braking reference and follow it
# if accepted, before the controlled stop; set it with +planner.evasive_stop=true (kept out of this file so that
# the config hashes of the shipped result directories stay valid)
# escape_headings (default 0, the paper): after a rejected projection, where standing would come within the
# clearance of a predicted obstacle, project this many escape references (a fan of headings) and follow the plan
# that keeps farthest away (planners/sogudiff/projection/escape.py); set it with +planner.escape_headings=8 (kept out of
# this file for the same reason)
