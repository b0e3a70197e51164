# SoGuDiff with its style applied only where a style can matter: the paper's planner (sogudiff.yaml) plus two
# options that are not in the paper. Within 1 m of the goal the neutral style is sampled (goal_neutral_radius),
# and the prox, pass and group axes are sampled at 0 in every step in which no pedestrian can come near enough
# to a path the robot can drive for them to change the expert's plan (style_gate; planners/sogudiff/style_gate.py).
# Both stop a style's bias in the robot's frame from keeping the robot turning beside its goal after the
# pedestrians have gone.
# Measured in docs/decisions.md ("The style gate"); the canonical set's table2_gated and fig5_sweep_gated use this
# file, its paper tables use sogudiff.yaml.
defaults:
  - sogudiff
  - _self_
goal_neutral_radius: 1.0
style_gate: true
