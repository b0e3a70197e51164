# LSTM-RL (Everett et al. 2018): LSTM over the pedestrians, farthest first.
# One-step lookahead over CrowdNav's 81 unicycle actions with the value network (baselines/value_rl);
# trained by `python -m baselines.value_rl.train model=lstm_rl` (imitation of ORCA, then deep V-learning).
_target_: baselines.value_rl.planner.ValueNetworkPlanner
model: lstm_rl
checkpoint: null          # null: the shipped baselines/value_rl/checkpoints/lstm_rl.pt; or a path
slots: 10                 # pedestrians read per step
threads: 1
