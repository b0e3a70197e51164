name: table2_single_axis
label: null
figure: null
env:
  dt: 0.25
  time_limit: 25.0
  robot_visible: false
  num_observed: 10
run:
  batch_size: 32
  seed: 0
  save_logs: false
  progress: false
  report: true
  flush_seconds: 2.0
planner:
  _target_: planners.sogudiff.planner.SoGuDiffPlanner
  checkpoint: null
  style:
    prox: 0
    pass: 0
    yield: -0.5
    group: 0
  style_weight: 5.0
  scene_weight: 1.0
  guidance_mode: per_axis
  normalize_weights: true
  num_samples: 5
  ddim_steps: 20
  use_projection: true
  threads: 1
  backend: fused
  seed: 0
  retry_candidates: 0
  goal_neutral_radius: 1.0
  style_gate: true
suite:
  name: geometric
  start: 0
  stop: null
  parts: 1
  part: 0
