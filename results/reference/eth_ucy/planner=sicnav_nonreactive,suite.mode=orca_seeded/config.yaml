name: table1_eth_ucy
label: sicnav (non-reactive lower level)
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
  _target_: baselines.sicnav.SicnavPlanner
  name: sicnav
  privileged: true
  human_model: orca
  robot_in_lower_level: false
  kkt_ped_lines: frozen
  horizon: 4
  goal_weight: 1.0
  terminal_goal_weight: 100.0
  omega_weight: 0.1
  slack_weight_l1: 10000.0
  slack_weight_l2: 1000000.0
  orca_slack_weight: 10000.0
  complementarity: fb
  complementarity_relax: 1.0e-08
  collision_buffer: 0.03
  swept_collision: true
  goal_time: 2.0
  ped_max_speed: 1.0
  orca_time_horizon: 2.0
  orca_time_horizon_obst: 0.5
  orca_neighbor_dist: 10.0
  orca_radius_margin: 0.01
  n_segments: 8
  segment_range: 3.0
  n_ped_obstacle_lines: 4
  max_iter: 40
  tol: 1.0e-06
  accept_violation: 0.0001
  max_cpu_time: 1000000.0
suite:
  name: eth_ucy
  mode: orca_seeded
  start: 0
  stop: null
  parts: 1
  part: 0
