# HEIGHT (Liu et al.): human-human self-attention, robot-human attention, optional lidar encoder, node GRU.
# Holonomic Gaussian head (the paper trains its Table I baselines holonomically); lidar only for scenes with walls.
name: height
lidar_beams: 0           # 180 for HEIGHT's obstacle-only scan (scenes with a map)
kwargs:
  slots: ${slots}
  embed: 64
  human_embed: 128
  heads: 8
  attention_dim: 128
  node_hidden: 128
  mlp_hidden: 256
  lidar_beams: ${rl_network.lidar_beams}
