# python -m planners.sogudiff.train data_dir=<demonstrations> [steps=...] [sogudiff_model=paper device=cuda]
defaults:
  - sogudiff_model: default
  - _self_

data_dir: ???
out_dir: outputs/sogudiff/${sogudiff_model.name}-${cfg_mode}   # last.pt (resumable), ema.pt (ships), CSV logs
cfg_mode: union          # union (released: per-axis and joint guidance) | joint (ablation: joint guidance only)
arms: auto               # auto: union -> [neutral, axis], joint -> [neutral, joint, corner]; or a list of arm names
steps: 200000
batch_size: 128
lr: 2.0e-4
lr_min: 1.0e-6
weight_decay: 1.0e-4
warmup_steps: 1000
grad_clip: 1.0
ema_decay: 0.995
ema_start: 1000          # the EMA is an exact copy of the weights before this step
dropout:                 # structured conditioning dropout (sogudiff-facts 4.5), one draw per sample
  union: {"null": 0.10, scene: 0.10, axis: 0.05, full: 0.60}    # axis: each of the four scene + axis i masks
  joint: {"null": 0.10, scene: 0.10, full: 0.80}
diffusion:
  num_train_timesteps: 100
  beta_schedule: squaredcos_cap_v2
val_fraction: 0.2        # split by scene, capped at val_max demonstrations
val_max: 10000
val_every: 2000
val_batches: 5
save_every: 5000
log_every: 100
sensitive_scene_weight: 1   # repeat every demonstration of a style-sensitive scene this often per epoch (1 = off)
sensitivity_threshold: 0.2  # m: a styled demonstration this far (largest waypoint gap) from all neutral ones of its scene
norm_samples: 100000     # demonstrations used for the z-score statistics
seed: 0
split_seed: 42
device: auto             # auto | cpu | cuda | cuda:N
threads: 1               # CPU intra-op threads (1 is fastest for these small ops; on a busy 2-core box 2 threads were 6x slower)
resume: true             # continue from out_dir/last.pt when it exists
progress: true

hydra:
  run:
    dir: ${out_dir}/.hydra
  job:
    chdir: false
