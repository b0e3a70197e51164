# NaviSTAR (Wang et al. 2023): spatio-temporal graph transformer, sized for a CPU.
# Holonomic velocity (trained holonomically with recurrent PPO, baselines/crowdnav_rl) tracked by the unicycle;
# trained by `python -m baselines.crowdnav_rl.train rl_network=navistar`.
_target_: baselines.crowdnav_rl.planner.RecurrentPPOPlanner
network: navistar
checkpoint: null          # null: the shipped baselines/crowdnav_rl/checkpoints/navistar.pt; or a path
threads: 1
