# SICNav (T-RO 2024), privileged ("SICNav-p"): bilevel MPC whose lower level is every pedestrian's ORCA
# choice as a KKT system, with the robot among each pedestrian's neighbours (the original algorithm,
# baselines-facts 5.1).  True pedestrian goals from SceneInfo.  Its variants inherit this file:
# sicnav_nonreactive (robot_in_lower_level: false), sicnav_np, mpc_cvmm.
_target_: baselines.sicnav.SicnavPlanner
name: sicnav
privileged: true
human_model: orca
robot_in_lower_level: true
kkt_ped_lines: frozen        # pedestrian-pedestrian half-planes from the warm-start rollout ("symbolic": all, ~10x slower)
horizon: 4                   # steps of 0.25 s
goal_weight: 1.0             # Q on x, y
terminal_goal_weight: 100.0  # terminal Q on x, y
omega_weight: 0.1            # R on omega
slack_weight_l1: 10000.0     # soft collision constraints
slack_weight_l2: 1000000.0
orca_slack_weight: 10000.0   # w_xi of the pedestrians' ORCA QP
complementarity: fb          # smoothed Fischer-Burmeister (lambda * (-g) = rho); "relaxed": -lambda g <= rho
complementarity_relax: 1.0e-8
collision_buffer: 0.03       # 0.02 buffer + 0.01 (facts 5.1)
swept_collision: true        # discs on the swept motion of each step (the simulator's collision test)
goal_time: 2.0               # unused when privileged
ped_max_speed: 1.0
orca_time_horizon: 2.0       # the simulator's pedestrians (sogudiff-facts 2.3)
orca_time_horizon_obst: 0.5
orca_neighbor_dist: 10.0
orca_radius_margin: 0.01
n_segments: 8                # map segment slots (capsules), maps only
segment_range: 3.0
n_ped_obstacle_lines: 4      # static ORCA half-plane slots per pedestrian and step, maps only
max_iter: 40                 # IPOPT iteration cap
tol: 1.0e-6
accept_violation: 1.0e-4     # an iterate stopped by the cap is used when its constraint violation is below this
max_cpu_time: 1000000.0
