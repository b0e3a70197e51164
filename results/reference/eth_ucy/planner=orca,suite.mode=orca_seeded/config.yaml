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
  _target_: baselines.orca_planner.OrcaPlanner
  safety_inflation: 0.15
  neighbor_dist: 10.0
  max_neighbors: 10
  time_horizon: 2.0
  time_horizon_obst: 0.5
  radius_margin: 0.01
  v_pref: null
  pedestrian_max_speed: 1.0
  use_map: true
suite:
  name: eth_ucy
  mode: orca_seeded
  start: 0
  stop: null
  parts: 1
  part: 0
