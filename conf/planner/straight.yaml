# Drive straight to the goal, ignoring everyone (a sanity baseline, not in the paper).
_target_: planners.simple.StraightToGoal
speed: 1.0
gain: 4.0
