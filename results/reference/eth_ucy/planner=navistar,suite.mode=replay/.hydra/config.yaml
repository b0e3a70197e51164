name: table1_eth_ucy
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
  _target_: baselines.crowdnav_rl.planner.RecurrentPPOPlanner
  network: navistar
  checkpoint: null
  threads: 1
suite:
  name: eth_ucy
  mode: replay
  start: 0
  stop: null
  parts: 1
  part: 0
