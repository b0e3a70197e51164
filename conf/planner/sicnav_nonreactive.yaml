# @package _global_
# SICNav with the lower level predicting the pedestrians' ORCA among themselves only (they ignore the
# robot, as in our simulator); no KKT needed for the robot's half-plane.  Global package: the file also
# sets the rows' display label.
defaults:
  - sicnav@planner
  - _self_
planner:
  robot_in_lower_level: false
label: sicnav (non-reactive lower level)
