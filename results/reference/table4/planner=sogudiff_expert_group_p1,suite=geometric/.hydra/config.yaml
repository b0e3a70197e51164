name: table4_ablations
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
  _target_: planners.sogudiff.expert.online_expert.OnlineExpertPlanner
  style:
    prox: 0.0
    pass: 0.0
    yield: 0.0
    group: 1.0
  budget: default
  seed: 0
  use_projection: true
suite:
  name: geometric
  start: 0
  stop: null
  parts: 1
  part: 0
