# The CPU model: one guided sample (N=5 candidates, 20 DDIM steps, 6 conditioning variants) within
# the 2-core latency budget (planners/sogudiff/README.md, "Compute budget").  Same token layout as the
# paper (65 tokens, 2-layer encoder); the U-Net runs on 16 two-waypoint patches with one residual
# block per level, cross-attention at the two coarsest levels and the mid block, additive skips,
# LayerNorm over channels and FiLM step modulation.
name: default
horizon: 32
token_dim: 64
encoder_layers: 2
encoder_heads: 4
encoder_ff: 128
map_channels: [16, 32]
map_groups: 8
patch: 2
channels: [32, 64, 96]
layers_per_block: 1
attention_levels: [1, 2]
attention_heads: 1
self_attention: false
feed_forward: false
transformer_proj: false
skip_style: level
skip_merge: add
mid_resnets: 1
upsample_conv: false
norm: layer
kernel_size: 3
norm_groups: 8
time_freq_dim: 32
time_embed_dim: 128
time_modulation: film
