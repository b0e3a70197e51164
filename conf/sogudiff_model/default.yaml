# The CPU model: one guided sample (N=5 candidates, 20 DDIM steps, 6 conditioning variants) within
# the 2-core latency budget (see planners/sogudiff/runtime/__init__.py, "Compute budget").  Same token layout as the
# paper (65 tokens, 2-layer encoder); the U-Net runs on 16 two-waypoint patches (levels of length
# 16/8/4) with one residual block per level, cross-attention at the coarsest level, the mid block
# and the two coarsest up levels, additive skips, LayerNorm over channels and FiLM step modulation.
name: default
horizon: 32
token_dim: 64
encoder_layers: 2
encoder_heads: 4
encoder_ff: 128
map_channels: [16, 32]
map_groups: 8
map_convs: 4            # 4x4 = 16 map tokens (the paper: 3 convs, 7x7 = 49); halves the encoder cost
patch: 2
channels: [32, 64, 96]
layers_per_block: 1
attention_levels: [2]          # down path: the conditioning enters at the coarsest level...
up_attention_levels: [1, 2]    # ...and in the up path; everything before it runs once per candidate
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
