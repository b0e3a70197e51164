# Social force robot baseline (DS-RNN / CrowdNav++ social_force.py variant, baselines-facts 7),
# holonomic velocity tracked by the unicycle; safety inflation of the robot radius (paper V).
_target_: baselines.sfm.SocialForcePlanner
safety_inflation: 0.15
A: 2.0                    # pedestrian repulsion strength
B: 1.0                    # pedestrian repulsion range [m]
KI: 1.0                   # inverse relaxation time [1/s]
obstacle_A: 10.0          # static-map repulsion strength (PySocialForce obstacle factor)
obstacle_B: 0.2           # static-map repulsion range [m] (PySocialForce sigma)
v_pref: null              # null -> the robot's v_max
use_map: true
