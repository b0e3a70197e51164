# ORCA robot baseline (RVO2 algorithm, envs/orca.py): holonomic velocity tracked by the unicycle.
# RVO2 parameters of the paper's pedestrians (sogudiff-facts 2.3); safety inflation of the robot radius (paper V).
_target_: baselines.orca_planner.OrcaPlanner
safety_inflation: 0.15
neighbor_dist: 10.0
max_neighbors: 10
time_horizon: 2.0
time_horizon_obst: 0.5
radius_margin: 0.01
v_pref: null              # null -> the robot's v_max
pedestrian_max_speed: 1.0
use_map: true
