# CADRL (Chen et al. 2017): pairwise value network, minimum over pedestrians.
# One-step lookahead over CrowdNav's 81 unicycle actions with the value network (baselines/value_rl);
# trained by `python -m baselines.value_rl.train model=cadrl` (imitation of ORCA, then deep V-learning).
_target_: baselines.value_rl.planner.ValueNetworkPlanner
model: cadrl
checkpoint: null          # null: the shipped baselines/value_rl/checkpoints/cadrl.pt; or a path
slots: 10                 # pedestrians read per step
threads: 1
