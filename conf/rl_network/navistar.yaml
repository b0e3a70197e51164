# NaviSTAR (Wang et al. 2023): spatial transformer + distance GCN, per-agent temporal transformer,
# cross-attention, fusion transformer. Sized for a CPU (original: d 128, FFN 1024, 3 layers, 8 heads, SAC).
name: navistar
lidar_beams: 0
kwargs:
  slots: ${slots}
  d: 64
  ffn: 256
  heads: 4
  window: 5
  actor_hidden: 256
