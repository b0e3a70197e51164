# DS-RNN (Liu et al. 2021): spatio-temporal graph RNN (edge GRUs, edge attention, node GRU).
# Holonomic velocity (trained holonomically with recurrent PPO, baselines/crowdnav_rl) tracked by the unicycle;
# trained by `python -m baselines.crowdnav_rl.train rl_network=dsrnn`.
_target_: baselines.crowdnav_rl.planner.RecurrentPPOPlanner
network: dsrnn
checkpoint: null          # null: the shipped baselines/crowdnav_rl/checkpoints/dsrnn.pt; or a path
threads: 1
