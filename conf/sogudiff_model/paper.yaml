# The facts' network (sogudiff-facts 4.2-4.3): ~20 M parameters, for GPUs.
# diffusers UNet1DConditionModel layout: block_out_channels (64, 128, 256), 3 layers per block,
# cross-attention (with self-attention and a GEGLU feed-forward) in every layer incl. the mid block,
# 8 heads, GroupNorm(32), additive step embedding (sinusoid 64 -> MLP 256), tokens of width 128.
name: paper
horizon: 32
token_dim: 128
encoder_layers: 2
encoder_heads: 4
encoder_ff: 512
map_channels: [32, 64]
map_groups: 8
map_convs: 3
patch: 1
channels: [64, 128, 256]
layers_per_block: 3
attention_levels: [0, 1, 2]
up_attention_levels: null
attention_heads: 8
self_attention: true
feed_forward: true
transformer_proj: true
skip_style: diffusers
skip_merge: concat
mid_resnets: 2
upsample_conv: true
norm: group
kernel_size: 3
norm_groups: 32
time_freq_dim: 64
time_embed_dim: 256
time_modulation: add
