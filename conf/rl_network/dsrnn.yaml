# DS-RNN (Liu et al. 2021): temporal and spatial edge GRUs, edge attention, node GRU, Gaussian head.
name: dsrnn
lidar_beams: 0
kwargs:
  slots: ${slots}
  edge_embed: 64
  edge_hidden: 256
  attention_dim: 64
  node_embed: 64
  node_hidden: 128
  output_dim: 256
  mlp_hidden: 256
