# SICNav-np: SICNav without privileged information; each pedestrian's goal is its position + 2 s x
# its velocity (goal_time).  Everything else as sicnav.yaml.
defaults:
  - sicnav
  - _self_
name: sicnav_np
privileged: false
