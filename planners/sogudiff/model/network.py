"""The SoGuDiff noise network eps_theta(tau^k, k, c, s) (paper Sec. IV-A, Fig. 2a).

Two parts:

* :class:`ConditionEncoder` maps the scene c (start (v0, omega0), goal, 10
  pedestrian slots with a validity mask, a 50x50 occupancy crop or the null map)
  and the style s (four per-axis tokens, each with its own learned null) to
  tokens (65 with the paper's 7x7 map tokens, 32 with the default's 4x4),
  processed jointly by a small pre-norm transformer encoder.  A
  *conditioning variant* says which token groups are kept: ``scene_keep [B]``
  (False = scene dropped: start/goal/pedestrians replaced by their learned null
  tokens and the map by the null map) and ``style_keep [B, 4]`` (False = that
  axis's token replaced by its learned null token).
* :class:`ConditionalUNet1D` denoises the ego-frame trajectory ``[B, 2, 32]``.  Its
  residual blocks are modulated by the diffusion-step embedding (additive bias or
  FiLM scale/shift) and followed, at the configured levels, by attention blocks
  that cross-attend to the encoded tokens (the key mask excludes absent
  pedestrian slots).

Inference helpers (used by :mod:`planners.sogudiff.runtime`): everything that
depends only on the conditioning (token encoder, cross-attention keys and
values) is computed once per planning step by :meth:`SoGuDiffModel.context_cache`;
everything that depends only on the diffusion step (time MLP and the per-block
modulation) once per sampler by :meth:`ConditionalUNet1D.time_cache`; the part of
the U-Net before the first cross-attention sees no conditioning and runs once per
candidate instead of once per candidate and variant (``variants`` argument of
:meth:`ConditionalUNet1D.forward`).

Two sizes are configured in ``conf/sogudiff_model/``: ``paper`` (the paper's
network, 22 M parameters, for GPUs) and ``default`` (0.68 M parameters, scaled
down for a 2-core CPU; the latency budget is in :mod:`planners.sogudiff.runtime`).
The checkpoint format (EMA weights, config, normalisation statistics, code version)
is in :mod:`planners.sogudiff.model.checkpoint`.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from typing import Optional

import torch
import torch.nn.functional as F
from torch import nn

from planners.sogudiff.conditioning import HORIZON, MAP_CELLS, NUM_OBSTACLES, NUM_STYLE_AXES

#: Bump when a change to this file makes old checkpoints unloadable.
MODEL_CODE_VERSION = 1



@dataclass
class ModelConfig:
    """Every size of the network; the defaults are ``conf/sogudiff_model/default.yaml``, ``paper.yaml`` holds the
    paper's values."""

    name: str = "default"
    horizon: int = HORIZON
    # -- token encoder
    token_dim: int = 64
    encoder_layers: int = 2
    encoder_heads: int = 4
    encoder_ff: int = 128
    map_channels: tuple = (16, 32)  # the CNN's first two widths; the third is token_dim
    map_groups: int = 8
    map_convs: int = 4  # stride-2 convolutions of the map CNN: 3 -> 7x7 = 49 tokens (the paper), 4 -> 4x4 = 16
    # -- denoiser
    patch: int = 2  # waypoints folded into channels before the U-Net (1 = none, as in the paper)
    channels: tuple = (32, 64, 96)  # block_out_channels, one per level
    layers_per_block: int = 1
    attention_levels: tuple = (2,)  # levels whose down-path layers cross-attend (the mid block always does)
    up_attention_levels: Optional[tuple] = (1, 2)  # levels whose up-path layers cross-attend (None: attention_levels)
    attention_heads: int = 1
    self_attention: bool = False  # BasicTransformerBlock's self-attention over the trajectory
    feed_forward: bool = False  # its GEGLU feed-forward
    transformer_proj: bool = False  # GroupNorm + 1x1 proj_in / proj_out around the attention block
    skip_style: str = "level"  # "diffusers": a skip per layer and per downsample; "level": one per level
    skip_merge: str = "add"  # "concat" (diffusers) or "add" (level skips only)
    mid_resnets: int = 1  # residual blocks in the mid block (the first is followed by cross-attention)
    upsample_conv: bool = False  # nearest x2 followed by a 3-tap conv (diffusers) or nearest only
    norm: str = "layer"  # "group" (GroupNorm over time and channel groups) or "layer" (LayerNorm over channels)
    kernel_size: int = 3
    norm_groups: int = 8
    time_freq_dim: int = 32
    time_embed_dim: int = 128
    time_modulation: str = "film"  # "add" (diffusers 'default') or "film" (scale/shift after norm2)

    def __post_init__(self):
        self.channels = tuple(int(c) for c in self.channels)
        self.map_channels = tuple(int(c) for c in self.map_channels)
        self.attention_levels = tuple(int(a) for a in self.attention_levels)
        if self.up_attention_levels is not None:
            self.up_attention_levels = tuple(int(a) for a in self.up_attention_levels)
        self.validate()

    def validate(self) -> None:
        def bad(key, value, allowed):
            raise ValueError(f"ModelConfig.{key} = {value!r}; allowed: {allowed}")

        if self.horizon != HORIZON:
            bad("horizon", self.horizon, f"{HORIZON} (the data format's 32 waypoints)")
        if self.patch not in (1, 2, 4):
            bad("patch", self.patch, "1, 2 or 4")
        n_levels = len(self.channels)
        if n_levels < 1:
            bad("channels", self.channels, "at least one level")
        length = self.horizon // self.patch
        if length % (2 ** (n_levels - 1)) != 0 or length // (2 ** (n_levels - 1)) < 1:
            bad("channels", self.channels, f"at most {int(math.log2(length)) + 1} levels for length {length}")
        for key in ("channels",):
            for c in getattr(self, key):
                if c % self.norm_groups or c % self.attention_heads:
                    bad(key, getattr(self, key), f"widths divisible by norm_groups={self.norm_groups} and "
                                                 f"attention_heads={self.attention_heads}")
        if self.token_dim % self.encoder_heads:
            bad("token_dim", self.token_dim, f"a multiple of encoder_heads={self.encoder_heads}")
        if self.map_convs not in (3, 4):
            bad("map_convs", self.map_convs, "3 (7x7 map tokens) or 4 (4x4)")
        if len(self.map_channels) != 2:
            bad("map_channels", self.map_channels, "two widths (the third is token_dim)")
        for c in (*self.map_channels, self.token_dim):
            if c % self.map_groups:
                bad("map_groups", self.map_groups,
                    f"a divisor of every map CNN width {self.map_channels + (self.token_dim,)}")
        if any(a < 0 or a >= n_levels for a in self.attention_levels):
            bad("attention_levels", self.attention_levels, f"levels in 0..{n_levels - 1}")
        if self.up_attention_levels is not None and any(a < 0 or a >= n_levels for a in self.up_attention_levels):
            bad("up_attention_levels", self.up_attention_levels, f"null or levels in 0..{n_levels - 1}")
        if self.layers_per_block < 1:
            bad("layers_per_block", self.layers_per_block, ">= 1")
        if self.skip_style not in ("diffusers", "level"):
            bad("skip_style", self.skip_style, "'diffusers' or 'level'")
        if self.skip_merge not in ("concat", "add"):
            bad("skip_merge", self.skip_merge, "'concat' or 'add'")
        if self.skip_merge == "add" and self.skip_style != "level":
            bad("skip_merge", self.skip_merge, "'concat' when skip_style = 'diffusers'")
        if self.norm not in ("group", "layer"):
            bad("norm", self.norm, "'group' or 'layer'")
        if self.mid_resnets < 1:
            bad("mid_resnets", self.mid_resnets, ">= 1")
        if self.time_modulation not in ("add", "film"):
            bad("time_modulation", self.time_modulation, "'add' or 'film'")
        if self.kernel_size % 2 != 1:
            bad("kernel_size", self.kernel_size, "an odd integer")
        if self.time_freq_dim % 2:
            bad("time_freq_dim", self.time_freq_dim, "an even integer")

    @classmethod
    def from_dict(cls, d: dict) -> "ModelConfig":
        names = {f.name for f in dataclasses.fields(cls)}
        unknown = sorted(set(d) - names)
        if unknown:
            raise ValueError(f"ModelConfig: unknown key(s) {unknown}; allowed keys are {sorted(names)}")
        return cls(**dict(d))

    def to_dict(self) -> dict:
        out = dataclasses.asdict(self)
        return {k: (list(v) if isinstance(v, tuple) else v) for k, v in out.items()}

    @property
    def up_levels(self) -> tuple:
        return self.attention_levels if self.up_attention_levels is None else self.up_attention_levels

    @property
    def num_tokens(self) -> int:
        return 2 + NUM_OBSTACLES + self.map_tokens + NUM_STYLE_AXES

    @property
    def map_tokens(self) -> int:
        side = MAP_CELLS
        for _ in range(self.map_convs):
            side = (side + 1) // 2
        return side * side


def _mlp(d_in: int, d: int) -> nn.Sequential:
    """Linear -> LayerNorm -> SiLU -> Linear (the paper's token MLP)."""
    return nn.Sequential(nn.Linear(d_in, d), nn.LayerNorm(d), nn.SiLU(), nn.Linear(d, d))


def _learned(*shape) -> nn.Parameter:
    return nn.Parameter(torch.randn(*shape) * 0.02)


# ----------------------------------------------------------------------------------------------
# Conditioning tokens and encoder
# ----------------------------------------------------------------------------------------------
class MapEncoder(nn.Module):
    """Stride-2 3x3 convolutions with GroupNorm + SiLU: 50 -> 25 -> 13 -> 7 (49 tokens, the paper's), or a
    fourth one to 4x4 = 16 tokens (``map_convs = 4``)."""

    def __init__(self, cfg: ModelConfig):
        super().__init__()
        c1, c2 = cfg.map_channels
        d, g = cfg.token_dim, cfg.map_groups
        layers = [nn.Conv2d(1, c1, 3, stride=2, padding=1), nn.GroupNorm(g, c1), nn.SiLU(),
                  nn.Conv2d(c1, c2, 3, stride=2, padding=1), nn.GroupNorm(g, c2), nn.SiLU(),
                  nn.Conv2d(c2, d, 3, stride=2, padding=1), nn.GroupNorm(g, d), nn.SiLU()]
        if cfg.map_convs == 4:
            layers += [nn.Conv2d(d, d, 3, stride=2, padding=1), nn.GroupNorm(g, d), nn.SiLU()]
        self.cnn = nn.Sequential(*layers)
        self.proj = nn.Linear(d, d)
        self.pos = _learned(cfg.map_tokens, d)

    def forward(self, occupancy: torch.Tensor) -> torch.Tensor:
        """``occupancy [B, 50, 50]`` (1 = occupied, row <-> y, col <-> x) -> ``[B, 49, d]``."""
        h = self.cnn(occupancy[:, None].float())
        return self.proj(h.flatten(2).transpose(1, 2)) + self.pos


class ConditionEncoder(nn.Module):
    """Scene and style tokens and the joint transformer encoder.

    Token order: start, goal, 10 pedestrian slots, 49 (or 16) map tokens, 4 style tokens.  Learned
    nulls: one per start/goal, one per pedestrian slot, 49 (16) null-map tokens (also used when the
    scene has no map), one per style axis.  Type embeddings are added after null substitution.
    """

    def __init__(self, cfg: ModelConfig):
        super().__init__()
        d = cfg.token_dim
        self.cfg = cfg
        self.start_mlp = _mlp(2, d)
        self.goal_mlp = _mlp(2, d)
        self.obstacle_mlp = _mlp(4, d)
        self.type_emb = _learned(3, d)  # start, goal, pedestrian (added after null substitution)
        self.null_start = _learned(d)
        self.null_goal = _learned(d)
        self.null_obstacles = _learned(NUM_OBSTACLES, d)  # one per slot
        self.map_encoder = MapEncoder(cfg)
        self.map_type = _learned(d)
        self.null_map = _learned(cfg.map_tokens, d)
        self.map_norm = nn.LayerNorm(d)
        self.style_mlps = nn.ModuleList([_mlp(1, d) for _ in range(NUM_STYLE_AXES)])
        self.style_type = _learned(NUM_STYLE_AXES, d)
        self.null_style = _learned(NUM_STYLE_AXES, d)
        self.style_norm = nn.LayerNorm(d)
        self.layers = nn.ModuleList([TokenEncoderLayer(d, cfg.encoder_heads, cfg.encoder_ff)
                                     for _ in range(cfg.encoder_layers)])
        self.out_norm = nn.LayerNorm(d)

    def forward(self, start, goal, obstacles, obstacle_mask, occupancy, has_map, style, scene_keep, style_keep,
                index: Optional[torch.Tensor] = None):
        """Encode ``B'`` conditioning variants of ``B`` scenes.

        Scene arrays are ``[B, ...]`` (normalised, see :mod:`planners.sogudiff.data.dataset`); ``style``,
        ``scene_keep`` and ``style_keep`` are ``[B', ...]`` and ``index [B']`` (default: ``B' = B``,
        one variant per scene) says which scene each variant belongs to, so the scene embeddings
        and the map CNN run once per scene.  Returns ``(tokens [B', 65, d], valid [B', 65])`` where
        ``valid`` is the attention key mask (True = attend): padded pedestrian slots are invalid
        unless the scene is dropped (then every slot holds its null token).  Their inputs are
        zeroed as well, so an absent slot cannot change the output.
        """
        obstacles = torch.where(obstacle_mask[..., None], obstacles, torch.zeros_like(obstacles))
        start_t = self.start_mlp(start)
        goal_t = self.goal_mlp(goal)
        obs_t = self.obstacle_mlp(obstacles)
        map_t = self.map_encoder(occupancy) + self.map_type
        if index is not None:
            start_t, goal_t, obs_t, map_t = start_t[index], goal_t[index], obs_t[index], map_t[index]
            obstacle_mask, has_map = obstacle_mask[index], has_map[index]
        keep = scene_keep[:, None]
        start_t = torch.where(keep, start_t, self.null_start) + self.type_emb[0]
        goal_t = torch.where(keep, goal_t, self.null_goal) + self.type_emb[1]
        obs_t = torch.where(keep[..., None], obs_t, self.null_obstacles) + self.type_emb[2]
        map_t = self.map_norm(torch.where((has_map & scene_keep)[:, None, None], map_t, self.null_map))
        style_t = torch.stack([mlp(style[:, i:i + 1]) + self.style_type[i] for i, mlp in enumerate(self.style_mlps)], 1)
        style_t = self.style_norm(torch.where(style_keep[..., None], style_t, self.null_style))
        tokens = torch.cat([start_t[:, None], goal_t[:, None], obs_t, map_t, style_t], dim=1)
        b = tokens.shape[0]
        ones = torch.ones(b, 2, dtype=torch.bool, device=tokens.device)
        rest = torch.ones(b, self.cfg.map_tokens + NUM_STYLE_AXES, dtype=torch.bool, device=tokens.device)
        valid = torch.cat([ones, obstacle_mask | ~keep, rest], dim=1)
        zero = torch.zeros((), device=tokens.device)
        bias = torch.where(valid, zero, torch.full_like(zero, float("-inf")))[:, None, None, :]
        h = tokens
        for layer in self.layers:
            h = layer(h, bias)
        return self.out_norm(h), valid


class TokenEncoderLayer(nn.Module):
    """Pre-norm transformer encoder layer (self-attention with a key bias, ReLU feed-forward, dropout 0)."""

    def __init__(self, d: int, heads: int, ff: int):
        super().__init__()
        self.heads = heads
        self.norm1 = nn.LayerNorm(d)
        self.qkv = nn.Linear(d, 3 * d)
        self.out = nn.Linear(d, d)
        self.norm2 = nn.LayerNorm(d)
        self.ff1 = nn.Linear(d, ff)
        self.ff2 = nn.Linear(ff, d)

    def forward(self, x: torch.Tensor, key_bias: torch.Tensor) -> torch.Tensor:
        b, t, d = x.shape
        dh = d // self.heads
        q, k, v = self.qkv(self.norm1(x)).view(b, t, 3, self.heads, dh).permute(2, 0, 3, 1, 4)
        o = F.scaled_dot_product_attention(q, k, v, attn_mask=key_bias)
        x = x + self.out(o.transpose(1, 2).reshape(b, t, d))
        return x + self.ff2(F.relu(self.ff1(self.norm2(x))))


# ----------------------------------------------------------------------------------------------
# Denoiser (channels-last internally: features are [M, L, C])
# ----------------------------------------------------------------------------------------------
def sinusoidal_embedding(t: torch.Tensor, dim: int) -> torch.Tensor:
    """Sinusoidal step embedding (diffusers' ``get_timestep_embedding`` with flip_sin_to_cos=True, shift 0)."""
    half = dim // 2
    freqs = torch.exp(-math.log(10000.0) * torch.arange(half, dtype=torch.float32, device=t.device) / half)
    args = t.float()[:, None] * freqs[None]
    return torch.cat([torch.cos(args), torch.sin(args)], dim=-1)


class TemporalConv(nn.Module):
    """A 1-D convolution over time on channels-last features ``[M, L, C]`` (zero padding, stride 1 or 2).

    Computed as one matrix product over the stacked neighbourhood (im2col): on a CPU this is about
    twice as fast as ``conv1d`` at these sizes.  The weight is stored as ``[k * C_in, C_out]``
    (tap-major), i.e. ``conv1d``'s ``weight.permute(2, 1, 0)``.
    """

    def __init__(self, c_in: int, c_out: int, kernel_size: int, stride: int = 1):
        super().__init__()
        self.k, self.stride, self.c_in = kernel_size, stride, c_in
        ref = nn.Conv1d(c_in, c_out, kernel_size)  # for PyTorch's default initialisation
        self.weight = nn.Parameter(ref.weight.detach().permute(2, 1, 0).reshape(kernel_size * c_in, c_out).clone())
        self.bias = nn.Parameter(ref.bias.detach().clone())

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        m, length, c = x.shape
        if self.k == 1 and self.stride == 1:
            return torch.addmm(self.bias, x.reshape(m * length, c), self.weight).view(m, length, -1)
        pad = self.k // 2
        xp = F.pad(x, (0, 0, pad, pad))
        out_len = (length + 2 * pad - self.k) // self.stride + 1
        s = self.stride
        taps = [xp[:, j:j + s * (out_len - 1) + 1:s] for j in range(self.k)]
        u = torch.cat(taps, dim=2).reshape(m * out_len, self.k * c)
        return torch.addmm(self.bias, u, self.weight).view(m, out_len, -1)


class ChannelNorm(nn.Module):
    """Normalisation of channels-last features: LayerNorm over channels, or GroupNorm over (time, group)."""

    def __init__(self, channels: int, kind: str, groups: int, affine: bool = True):
        super().__init__()
        self.kind = kind
        if kind == "layer":
            self.norm = nn.LayerNorm(channels, elementwise_affine=affine)
        else:
            self.norm = nn.GroupNorm(groups, channels, affine=affine)

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        if self.kind == "layer":
            return self.norm(x)
        return self.norm(x.transpose(1, 2)).transpose(1, 2)


class ResBlock1D(nn.Module):
    """Pre-activation residual block: norm -> SiLU -> conv -> step modulation -> norm -> SiLU -> conv, + shortcut.

    The diffusion-step embedding enters either as an additive per-channel bias after the first
    convolution (``add``, diffusers' default) or as a FiLM scale/shift of the second norm
    (``film``, the norm then has no affine of its own).
    """

    def __init__(self, c_in: int, c_out: int, cfg: ModelConfig):
        super().__init__()
        k, g, kind = cfg.kernel_size, cfg.norm_groups, cfg.norm
        self.film = cfg.time_modulation == "film"
        self.norm1 = ChannelNorm(c_in, kind, g)
        self.conv1 = TemporalConv(c_in, c_out, k)
        self.time_proj = nn.Linear(cfg.time_embed_dim, c_out * (2 if self.film else 1))
        self.norm2 = ChannelNorm(c_out, kind, g, affine=not self.film)
        self.conv2 = TemporalConv(c_out, c_out, k)
        self.shortcut = TemporalConv(c_in, c_out, 1) if c_in != c_out else None

    def time_terms(self, temb_act: torch.Tensor):
        """The block's step modulation from SiLU(step embedding) ``[B, E]``: a bias ``[B, 1, c]``
        (``add``) or the pair ``(1 + scale, shift)`` (``film``)."""
        p = self.time_proj(temb_act)[:, None, :]
        if self.film:
            scale, shift = p.chunk(2, dim=-1)
            return (1.0 + scale, shift)
        return (p,)

    def forward(self, x: torch.Tensor, time_terms) -> torch.Tensor:
        h = self.conv1(F.silu(self.norm1(x)))
        if self.film:
            h = torch.addcmul(time_terms[1], self.norm2(h), time_terms[0])
        else:
            h = self.norm2(h + time_terms[0])
        h = self.conv2(F.silu(h))
        return (x if self.shortcut is None else self.shortcut(x)) + h


class CrossAttention(nn.Module):
    """Multi-head attention from trajectory features to the encoded tokens (keys/values cacheable)."""

    def __init__(self, channels: int, context_dim: int, heads: int):
        super().__init__()
        self.heads = heads
        self.q = nn.Linear(channels, channels, bias=False)
        self.k = nn.Linear(context_dim, channels, bias=False)
        self.v = nn.Linear(context_dim, channels, bias=False)
        self.out = nn.Linear(channels, channels)

    def kv(self, context: torch.Tensor):
        """Keys ``[B', heads, c/heads, T]`` (pre-transposed, pre-scaled by 1/sqrt(c/heads)) and
        values ``[B', heads, T, c/heads]`` of the tokens ``[B', T, d]``."""
        b, t, _ = context.shape
        dh = self.q.out_features // self.heads
        k = self.k(context).view(b, t, self.heads, dh).permute(0, 2, 3, 1) * (dh ** -0.5)
        v = self.v(context).view(b, t, self.heads, dh).transpose(1, 2)
        return k.contiguous(), v.contiguous()

    def forward(self, x: torch.Tensor, kv, key_bias: torch.Tensor, group: int) -> torch.Tensor:
        """``x [B'*group, L, c]``: ``group`` consecutive samples share one token set (one row of ``kv``);
        ``key_bias [B', 1, 1, T]`` is 0 for valid and -inf for masked keys."""
        n, length, c = x.shape
        k, v = kv
        h = self.heads
        q = self.q(x).view(n // group, group * length, h, c // h)
        if h > 1:
            q = q.transpose(1, 2)
        else:
            q = q.view(n // group, 1, group * length, c)
        a = torch.softmax(torch.matmul(q, k) + key_bias, dim=-1)
        o = torch.matmul(a, v)
        o = o.transpose(1, 2).reshape(n, length, c) if h > 1 else o.view(n, length, c)
        return self.out(o)


class SelfAttention(nn.Module):
    def __init__(self, channels: int, heads: int):
        super().__init__()
        self.heads = heads
        self.qkv = nn.Linear(channels, 3 * channels, bias=False)
        self.out = nn.Linear(channels, channels)

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        n, length, c = x.shape
        q, k, v = self.qkv(x).view(n, length, 3, self.heads, c // self.heads).permute(2, 0, 3, 1, 4)
        o = F.scaled_dot_product_attention(q, k, v)
        return self.out(o.transpose(1, 2).reshape(n, length, c))


class GEGLU(nn.Module):
    def __init__(self, channels: int, mult: int = 4):
        super().__init__()
        self.proj = nn.Linear(channels, 2 * mult * channels)
        self.out = nn.Linear(mult * channels, channels)

    def forward(self, x):
        a, gate = self.proj(x).chunk(2, dim=-1)
        return self.out(a * F.gelu(gate))


class AttentionBlock1D(nn.Module):
    """Transformer1D-like block over the trajectory: [self-attn], cross-attn, [GEGLU FF].

    The lean form (default config) is ``x + CrossAttn(LN(x))``; the paper form adds GroupNorm +
    proj_in/proj_out, self-attention and the GEGLU feed-forward, each pre-normed with a residual.
    """

    def __init__(self, channels: int, cfg: ModelConfig):
        super().__init__()
        self.proj = cfg.transformer_proj
        if self.proj:
            self.norm_in = ChannelNorm(channels, "group", cfg.norm_groups)
            self.proj_in = nn.Linear(channels, channels)
            self.proj_out = nn.Linear(channels, channels)
        self.self_attn = None
        if cfg.self_attention:
            self.norm_sa = nn.LayerNorm(channels)
            self.self_attn = SelfAttention(channels, cfg.attention_heads)
        self.norm_ca = nn.LayerNorm(channels)
        self.cross_attn = CrossAttention(channels, cfg.token_dim, cfg.attention_heads)
        self.ff = None
        if cfg.feed_forward:
            self.norm_ff = nn.LayerNorm(channels)
            self.ff = GEGLU(channels)

    def forward(self, x: torch.Tensor, kv, key_bias: torch.Tensor, group: int) -> torch.Tensor:
        h = self.proj_in(self.norm_in(x)) if self.proj else x
        if self.self_attn is not None:
            h = h + self.self_attn(self.norm_sa(h))
        h = h + self.cross_attn(self.norm_ca(h), kv, key_bias, group)
        if self.ff is not None:
            h = h + self.ff(self.norm_ff(h))
        return x + self.proj_out(h) if self.proj else h


class ConditionalUNet1D(nn.Module):
    """1-D U-Net eps_theta over ``[B, 2, 32]`` with step modulation and cross-attention.

    Built as a flat plan of layers so the sampler can run the conditioning-free prefix (before the
    first cross-attention) once per candidate (``variants`` in :meth:`forward`).  Skips are
    concatenated (``skip_merge = concat``, diffusers) or added after the first layer of the up
    level (``add``, cheaper).
    """

    def __init__(self, cfg: ModelConfig):
        super().__init__()
        self.cfg = cfg
        ch = cfg.channels
        n_levels = len(ch)
        c_io = 2 * cfg.patch
        self.time_mlp = nn.Sequential(nn.Linear(cfg.time_freq_dim, cfg.time_embed_dim), nn.SiLU(),
                                      nn.Linear(cfg.time_embed_dim, cfg.time_embed_dim))
        self.conv_in = TemporalConv(c_io, ch[0], cfg.kernel_size)
        layers = nn.ModuleList()
        plan: list[tuple] = []  # (kind, module index or None, flags)
        skip_ch: list[int] = []

        def add(kind, module=None, **flags):
            if module is not None:
                layers.append(module)
            plan.append((kind, len(layers) - 1 if module is not None else None, flags))

        per_layer = cfg.skip_style == "diffusers"
        concat = cfg.skip_merge == "concat"
        c = ch[0]
        if per_layer:
            add("push")
            skip_ch.append(c)
        for i, c_out in enumerate(ch):
            for _ in range(cfg.layers_per_block):
                add("res", ResBlock1D(c, c_out, cfg))
                c = c_out
                if i in cfg.attention_levels:
                    add("attn", AttentionBlock1D(c, cfg))
                if per_layer:
                    add("push")
                    skip_ch.append(c)
            if not per_layer:
                add("push")
                skip_ch.append(c)
            if i < n_levels - 1:
                add("down", TemporalConv(c, c, 3, stride=2))
                if per_layer:
                    add("push")
                    skip_ch.append(c)
        for j in range(cfg.mid_resnets):
            add("res", ResBlock1D(c, c, cfg))
            if j == 0:
                add("attn", AttentionBlock1D(c, cfg))
        for i in reversed(range(n_levels)):
            c_out = ch[i]
            n_layers = cfg.layers_per_block + 1 if per_layer else cfg.layers_per_block
            for j in range(n_layers):
                takes_skip = per_layer or j == 0
                c_skip = skip_ch.pop() if takes_skip else 0
                if takes_skip and concat:
                    add("res", ResBlock1D(c + c_skip, c_out, cfg), skip="concat")
                else:
                    if takes_skip and c_skip != c_out:
                        raise ValueError(f"skip_merge = 'add' needs matching widths, got {c_skip} and {c_out}")
                    add("res", ResBlock1D(c, c_out, cfg), skip="add" if takes_skip else None)
                c = c_out
                if i in cfg.up_levels:
                    add("attn", AttentionBlock1D(c, cfg))
            if i > 0:
                add("up", TemporalConv(c, c, 3) if cfg.upsample_conv else None)
        assert not skip_ch
        self.layers = layers
        self.plan = plan
        self.norm_out = ChannelNorm(c, cfg.norm, cfg.norm_groups)
        self.conv_out = TemporalConv(c, c_io, cfg.kernel_size)
        self.res_indices = [idx for kind, idx, _ in plan if kind == "res"]
        self.attn_indices = [idx for kind, idx, _ in plan if kind == "attn"]
        self.first_attention = next(p for p, (kind, _, _) in enumerate(plan) if kind == "attn")

    # -- caches ------------------------------------------------------------------------------------
    def time_cache(self, t: torch.Tensor) -> list:
        """Per-residual-block step modulation for steps ``t [B]`` (depends on the step only)."""
        temb = F.silu(self.time_mlp(sinusoidal_embedding(t, self.cfg.time_freq_dim)))
        return [self.layers[i].time_terms(temb) for i in self.res_indices]

    def kv_cache(self, tokens: torch.Tensor) -> list:
        """Cross-attention keys/values of every attention block for tokens ``[B', T, d]``."""
        return [self.layers[i].cross_attn.kv(tokens) for i in self.attn_indices]

    @staticmethod
    def key_bias(key_mask: torch.Tensor) -> torch.Tensor:
        """Additive attention bias ``[B', 1, 1, T]``: 0 where ``key_mask`` is True, -inf elsewhere."""
        zero = torch.zeros((), dtype=torch.float32, device=key_mask.device)
        return torch.where(key_mask, zero, torch.full_like(zero, float("-inf")))[:, None, None, :]

    def forward(self, x: torch.Tensor, time_terms: list, kv: list, key_bias: torch.Tensor,
                variants: int = 1, group: int = 1) -> torch.Tensor:
        """Predict the noise.

        ``x [M, 2, 32]`` (normalised, noised trajectories); ``time_terms`` from :meth:`time_cache`
        (batch 1, i.e. one step for all rows, or one step per row); ``kv`` from :meth:`kv_cache`
        and ``key_bias`` from :meth:`key_bias` for ``M * variants / group`` token sets.  With
        ``variants = V > 1`` the input holds ``M = S * group`` candidates (S scenes, ``group``
        candidates each), the conditioning-free prefix runs on them once and the rest runs for each
        of the ``V`` variants; the output is ``[S * V * group, 2, 32]`` ordered (scene, variant,
        candidate).  Candidate rows that share a token set attend to it together.
        """
        m = x.shape[0]
        p = self.cfg.patch
        h = self.conv_in(x.transpose(1, 2).reshape(m, self.cfg.horizon // p, 2 * p))
        skips = []
        res_i = attn_i = 0
        for step, (kind, idx, flags) in enumerate(self.plan):
            if step == self.first_attention and variants > 1:
                h = _expand_variants(h, variants, group)
                skips = [_expand_variants(s, variants, group) for s in skips]
            if kind == "push":
                skips.append(h)
            elif kind == "res":
                merge = flags.get("skip")
                if merge == "concat":
                    h = torch.cat([h, skips.pop()], dim=2)
                h = self.layers[idx](h, time_terms[res_i])
                if merge == "add":
                    h = h + skips.pop()
                res_i += 1
            elif kind == "attn":
                h = self.layers[idx](h, kv[attn_i], key_bias, group)
                attn_i += 1
            elif kind == "down":
                h = self.layers[idx](h)
            elif kind == "up":
                m, length, c = h.shape
                h = h[:, :, None, :].expand(m, length, 2, c).reshape(m, 2 * length, c)
                if idx is not None:
                    h = self.layers[idx](h)
        out = self.conv_out(F.silu(self.norm_out(h)))
        return out.reshape(out.shape[0], self.cfg.horizon, 2).transpose(1, 2)


def _expand_variants(h: torch.Tensor, variants: int, group: int) -> torch.Tensor:
    """``[S*group, ...]`` -> ``[S*variants*group, ...]`` ordered (scene, variant, candidate)."""
    s = h.shape[0] // group
    rest = h.shape[1:]
    return h.reshape(s, 1, group, *rest).expand(s, variants, group, *rest).reshape(s * variants * group, *rest)


class SoGuDiffModel(nn.Module):
    """eps_theta(tau^k, k, c, s): the condition encoder plus the 1-D conditional U-Net."""

    def __init__(self, cfg: ModelConfig):
        super().__init__()
        self.cfg = cfg
        self.encoder = ConditionEncoder(cfg)
        self.unet = ConditionalUNet1D(cfg)

    def forward(self, x, t, cond: dict, style, scene_keep, style_keep):
        """Training forward: one variant per sample.  ``cond`` holds normalised tensors ``start``,
        ``goal``, ``obstacles``, ``obstacle_mask``, ``map``, ``has_map``; ``t [B]`` integer steps."""
        tokens, valid = self.encoder(cond["start"], cond["goal"], cond["obstacles"], cond["obstacle_mask"],
                                     cond["map"], cond["has_map"], style, scene_keep, style_keep)
        return self.unet(x, self.unet.time_cache(t), self.unet.kv_cache(tokens), self.unet.key_bias(valid))

    def context_cache(self, cond: dict, style, scene_keep, style_keep, index=None):
        """Tokens -> (cross-attention K/V list, key bias): computed once per planning step."""
        tokens, valid = self.encoder(cond["start"], cond["goal"], cond["obstacles"], cond["obstacle_mask"],
                                     cond["map"], cond["has_map"], style, scene_keep, style_keep, index)
        return self.unet.kv_cache(tokens), self.unet.key_bias(valid)


def count_parameters(module: nn.Module) -> int:
    return sum(p.numel() for p in module.parameters())
