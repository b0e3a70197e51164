# RGL (Chen et al. 2020): relational graph value network, pedestrians propagated at constant velocity.
# One-step lookahead over CrowdNav's 81 unicycle actions with the value network (baselines/value_rl);
# trained by `python -m baselines.value_rl.train model=rgl optimizer=adam il.lr=0.001` (imitation of ORCA,
# then deep V-learning).
_target_: baselines.value_rl.planner.ValueNetworkPlanner
model: rgl
checkpoint: null          # null: the shipped baselines/value_rl/checkpoints/rgl.pt; or a path
slots: 10                 # pedestrians read per step
threads: 1
