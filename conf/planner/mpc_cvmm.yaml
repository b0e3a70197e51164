# MPC-CVMM: the SICNav MPC with constant-velocity pedestrians and no lower level.
# Everything else as sicnav.yaml (its lower-level keys are unused here).
defaults:
  - sicnav
  - _self_
name: mpc_cvmm
privileged: false
human_model: cv
robot_in_lower_level: false
