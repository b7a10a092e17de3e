#!/usr/bin/python3
"""Exports a randomly initialised ViT-S/14 + DPT depth network to TorchScript (torch.jit.trace).

It has the architecture of Depth Anything V2 metric, small variant: a DINOv2-style ViT-S/14 encoder
(patch 14, width 384, 12 blocks, 6 heads, learned position embedding for a 37x37 grid interpolated
to the input grid) and a DPT decoder (features of blocks 2/5/8/11 reassembled at 1/4, 1/8, 1/16 and
1/32 scale, four fusion blocks, a depth head ending in sigmoid * max_depth, so depth is positive).
The weights are random: the file proves and benchmarks DropD's libtorch path (speed, shapes,
dynamic input sizes) without the real weights, which cannot be downloaded here. Nothing is
downloaded; run with Debian's Python (python3-torch):

  /usr/bin/python3 scripts/export_vit_dpt_random.py --output build/test_models/vit_dpt_random.pt

The shape-dependent steps (position-embedding interpolation, token-to-map reshapes, upsampling to a
skip connection) are TorchScript functions, so the traced graph accepts any H, W that are multiples
of 14, like an export of the real model would need. --nan-output also writes a tiny model whose
output is NaN wherever the red channel exceeds 0.5 and 2 m elsewhere (tests of NaN handling).
"""

import argparse
from pathlib import Path

import torch
import torch.nn as nn
import torch.nn.functional as F

PATCH = 14
POS_GRID = 37  # DINOv2 position embeddings are trained for 518 / 14 = 37 cells per side


@torch.jit.script
def add_position_embedding(tokens: torch.Tensor, pos: torch.Tensor,
                           image: torch.Tensor) -> torch.Tensor:
    grid_h = image.shape[2] // 14
    grid_w = image.shape[3] // 14
    side = int(float(pos.shape[1] - 1) ** 0.5 + 0.5)
    patch_pos = pos[:, 1:].reshape(1, side, side, -1).permute(0, 3, 1, 2)
    patch_pos = F.interpolate(patch_pos, size=(grid_h, grid_w), mode="bicubic",
                              align_corners=False)
    patch_pos = patch_pos.permute(0, 2, 3, 1).reshape(1, grid_h * grid_w, -1)
    return tokens + torch.cat([pos[:, :1], patch_pos], dim=1)


@torch.jit.script
def tokens_to_map(tokens: torch.Tensor, image: torch.Tensor) -> torch.Tensor:
    grid_h = image.shape[2] // 14
    grid_w = image.shape[3] // 14
    return tokens.permute(0, 2, 1).reshape(tokens.shape[0], tokens.shape[2], grid_h, grid_w)


@torch.jit.script
def resize_to(x: torch.Tensor, height: int, width: int) -> torch.Tensor:
    return F.interpolate(x, size=(height, width), mode="bilinear", align_corners=True)


@torch.jit.script
def resize_like(x: torch.Tensor, reference: torch.Tensor) -> torch.Tensor:
    return resize_to(x, reference.shape[2], reference.shape[3])


@torch.jit.script
def resize_to_image(x: torch.Tensor, image: torch.Tensor) -> torch.Tensor:
    return resize_to(x, (image.shape[2] // 14) * 14, (image.shape[3] // 14) * 14)


@torch.jit.script
def upsample_twice(x: torch.Tensor) -> torch.Tensor:
    return resize_to(x, x.shape[2] * 2, x.shape[3] * 2)


class Attention(nn.Module):
    def __init__(self, dim, heads):
        super().__init__()
        self.heads = heads
        self.scale = (dim // heads) ** -0.5
        self.qkv = nn.Linear(dim, dim * 3)
        self.proj = nn.Linear(dim, dim)

    def forward(self, x):
        qkv = self.qkv(x).reshape(x.shape[0], -1, 3, self.heads, x.shape[2] // self.heads)
        q, k, v = qkv.permute(2, 0, 3, 1, 4).unbind(0)
        weights = (q * self.scale) @ k.transpose(-2, -1)
        out = (weights.softmax(dim=-1) @ v).transpose(1, 2)
        return self.proj(out.reshape(x.shape[0], -1, x.shape[2]))


class Block(nn.Module):
    def __init__(self, dim, heads, mlp_ratio=4):
        super().__init__()
        self.norm1 = nn.LayerNorm(dim, eps=1e-6)
        self.attn = Attention(dim, heads)
        self.ls1 = nn.Parameter(torch.ones(dim))  # LayerScale
        self.norm2 = nn.LayerNorm(dim, eps=1e-6)
        self.mlp = nn.Sequential(nn.Linear(dim, dim * mlp_ratio), nn.GELU(),
                                 nn.Linear(dim * mlp_ratio, dim))
        self.ls2 = nn.Parameter(torch.ones(dim))

    def forward(self, x):
        x = x + self.ls1 * self.attn(self.norm1(x))
        return x + self.ls2 * self.mlp(self.norm2(x))


class VitEncoder(nn.Module):
    def __init__(self, dim=384, depth=12, heads=6, taps=(2, 5, 8, 11)):
        super().__init__()
        self.patch_embed = nn.Conv2d(3, dim, kernel_size=PATCH, stride=PATCH)
        self.cls_token = nn.Parameter(torch.randn(1, 1, dim) * 0.02)
        self.pos_embed = nn.Parameter(torch.randn(1, 1 + POS_GRID * POS_GRID, dim) * 0.02)
        self.blocks = nn.ModuleList([Block(dim, heads) for _ in range(depth)])
        self.norm = nn.LayerNorm(dim, eps=1e-6)
        self.taps = taps

    def forward(self, image):
        x = self.patch_embed(image).flatten(2).transpose(1, 2)
        x = torch.cat([self.cls_token.expand(x.shape[0], -1, -1), x], dim=1)
        x = add_position_embedding(x, self.pos_embed, image)
        features = []
        for i, block in enumerate(self.blocks):
            x = block(x)
            if i in self.taps:
                features.append(self.norm(x)[:, 1:])  # drop the class token (use_clstoken=False)
        return features


class ResidualConvUnit(nn.Module):
    def __init__(self, features):
        super().__init__()
        self.conv1 = nn.Conv2d(features, features, 3, padding=1)
        self.conv2 = nn.Conv2d(features, features, 3, padding=1)

    def forward(self, x):
        return x + self.conv2(F.relu(self.conv1(F.relu(x))))


class FusionBlock(nn.Module):
    def __init__(self, features):
        super().__init__()
        self.skip_unit = ResidualConvUnit(features)
        self.unit = ResidualConvUnit(features)
        self.out_conv = nn.Conv2d(features, features, 1)

    def forward(self, x, skip=None, reference=None):
        if skip is not None:
            x = x + self.skip_unit(skip)
        x = self.unit(x)
        x = upsample_twice(x) if reference is None else resize_like(x, reference)
        return self.out_conv(x)


class DptHead(nn.Module):
    def __init__(self, dim=384, features=64, channels=(48, 96, 192, 384), max_depth=20.0):
        super().__init__()
        self.projects = nn.ModuleList([nn.Conv2d(dim, c, 1) for c in channels])
        self.resize = nn.ModuleList([
            nn.ConvTranspose2d(channels[0], channels[0], 4, stride=4),
            nn.ConvTranspose2d(channels[1], channels[1], 2, stride=2),
            nn.Identity(),
            nn.Conv2d(channels[3], channels[3], 3, stride=2, padding=1)])
        self.layer_rn = nn.ModuleList([nn.Conv2d(c, features, 3, padding=1, bias=False)
                                       for c in channels])
        self.fusion = nn.ModuleList([FusionBlock(features) for _ in range(4)])
        self.output_conv1 = nn.Conv2d(features, features // 2, 3, padding=1)
        self.output_conv2 = nn.Sequential(
            nn.Conv2d(features // 2, 32, 3, padding=1), nn.ReLU(), nn.Conv2d(32, 1, 1),
            nn.Sigmoid())
        self.max_depth = max_depth

    def forward(self, features, image):
        layers = []
        for i, tokens in enumerate(features):
            x = self.resize[i](self.projects[i](tokens_to_map(tokens, image)))
            layers.append(self.layer_rn[i](x))
        path = self.fusion[3](layers[3], reference=layers[2])
        path = self.fusion[2](path, layers[2], reference=layers[1])
        path = self.fusion[1](path, layers[1], reference=layers[0])
        path = self.fusion[0](path, layers[0])
        out = resize_to_image(self.output_conv1(path), image)
        return self.output_conv2(out) * self.max_depth


class VitDptDepth(nn.Module):
    """forward(image [1,3,H,W] ImageNet-normalised, H and W multiples of 14) -> depth [1,H,W]."""

    def __init__(self, max_depth):
        super().__init__()
        self.pretrained = VitEncoder()
        self.depth_head = DptHead(max_depth=max_depth)

    def forward(self, image):
        return self.depth_head(self.pretrained(image), image).squeeze(1)


class NanDepth(nn.Module):
    """depth [1,1,H,W]: NaN where the red channel of a [0,1] RGB input exceeds 0.5, else 2 m."""

    def forward(self, image):
        red = image[:, 0:1]
        return torch.where(red > 0.5, torch.full_like(red, float("nan")), torch.full_like(red, 2.0))


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--output", required=True, type=Path)
    parser.add_argument("--trace-size", type=int, nargs=2, default=(518, 518), metavar=("H", "W"))
    parser.add_argument("--max-depth", type=float, default=20.0,
                        help="metres; Depth Anything V2 metric uses 20 indoors (Hypersim)")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--nan-output", type=Path, help="also write the NaN test model here")
    args = parser.parse_args()

    torch.manual_seed(args.seed)
    torch.set_num_threads(2)
    model = VitDptDepth(args.max_depth).eval()
    with torch.no_grad():
        example = torch.randn(1, 3, *args.trace_size)
        traced = torch.jit.trace(model, example)
        # The trace must generalise to other multiples of 14 (it would silently bake in the trace
        # size if a shape computation escaped the scripted helpers).
        probe = torch.randn(1, 3, 266, 350)
        expected = model(probe)
        got = traced(probe)
        if got.shape != (1, 266, 350) or not torch.allclose(got, expected, atol=1e-4, rtol=1e-4):
            raise SystemExit(f"traced model does not generalise: {tuple(got.shape)}")
    args.output.parent.mkdir(parents=True, exist_ok=True)
    traced.save(str(args.output))
    params = sum(p.numel() for p in model.parameters())
    print(f"wrote {args.output}: ViT-S/14 + DPT, {params / 1e6:.1f} M random parameters, traced at "
          f"{args.trace_size[0]}x{args.trace_size[1]}, checked at 266x350")
    if args.nan_output:
        args.nan_output.parent.mkdir(parents=True, exist_ok=True)
        torch.jit.trace(NanDepth().eval(), torch.rand(1, 3, 56, 56)).save(str(args.nan_output))
        print(f"wrote {args.nan_output}")


if __name__ == "__main__":
    main()
