# SARL (Chen et al. 2019): pairwise embeddings pooled by self-attention.
# One-step lookahead over CrowdNav's 81 unicycle actions with the value network (baselines/value_rl);
# trained by `python -m baselines.value_rl.train model=sarl` (imitation of ORCA, then deep V-learning).
_target_: baselines.value_rl.planner.ValueNetworkPlanner
model: sarl
checkpoint: null          # null: the shipped baselines/value_rl/checkpoints/sarl.pt; or a path
slots: 10                 # pedestrians read per step
threads: 1
