# HEIGHT (Liu et al.): human-human and robot-human attention, node GRU.
# Holonomic velocity (trained holonomically with recurrent PPO, baselines/crowdnav_rl) tracked by the unicycle;
# trained by `python -m baselines.crowdnav_rl.train rl_network=height`.
_target_: baselines.crowdnav_rl.planner.RecurrentPPOPlanner
network: height
checkpoint: null          # null: the shipped baselines/crowdnav_rl/checkpoints/height.pt; or a path
threads: 1
