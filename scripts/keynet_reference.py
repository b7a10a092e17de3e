#!/usr/bin/python3
"""Reference Key.Net score map in PyTorch, to check DropD's C++ implementation.

Builds the Key.Net network (Barroso-Laguna et al., ICCV 2019) as its PyTorch release defines it,
with module names matching the release's state dict so that load_state_dict(strict=True) checks
the mapping, and writes the score map of one grayscale image.

Facts taken from the release and from kornia (re-implemented here with plain torch because kornia
is not a Debian package):
  * input: grayscale image / 255, float32, shape [1, 1, H, W];
  * handcrafted block: kornia.spatial_gradient (3x3 Sobel, kernel normalised by its L1 norm = 8,
    replicate padding, correlation); second order = spatial_gradient of dx (-> dxx, dxy) and of
    dy (-> dyy); channels [dx, dy, dx^2, dy^2, dx*dy, dxy, dxy^2, dxx, dyy, dxx*dyy];
  * learnable block: 3 x (Conv2d 5x5 pad 2, BatchNorm2d, ReLU), 10 -> 8 -> 8 -> 8, eval mode;
  * 3 internal levels; level i+1 = custom_pyrdown(level i, 1.2): 5x5 binomial blur / 256 with
    reflect padding, then bilinear interpolation (align_corners=False) to int(h // 1.2) x
    int(w // 1.2);
  * level features are interpolated bilinearly back to H x W and concatenated (24 channels);
  * last_conv: Conv2d 24 -> 1, 5x5, pad 2, then ReLU.

Output file format (little-endian): int32 rows, int32 cols, then rows * cols float32.

Usage: /usr/bin/python3 scripts/keynet_reference.py --weights keynet_pytorch.pth \
           --image frame.png --out score.bin
"""

import argparse
import struct
import sys

import numpy as np
import torch
import torch.nn as nn
import torch.nn.functional as F

INTERNAL_FACTOR = 1.2
NUM_FILTERS = 8
NUM_LEVELS = 3


def spatial_gradient(x):
    """[B, C, H, W] -> ([B, C, H, W] d/dx, [B, C, H, W] d/dy), kornia's normalised Sobel."""
    kx = torch.tensor([[-1.0, 0.0, 1.0], [-2.0, 0.0, 2.0], [-1.0, 0.0, 1.0]]) / 8.0
    ky = kx.t().contiguous()
    b, c, h, w = x.shape
    padded = F.pad(x.reshape(b * c, 1, h, w), [1, 1, 1, 1], mode="replicate")
    weight = torch.stack([kx, ky]).unsqueeze(1)  # [2, 1, 3, 3]
    out = F.conv2d(padded, weight).reshape(b, c, 2, h, w)
    return out[:, :, 0], out[:, :, 1]


def custom_pyrdown(x, factor=INTERNAL_FACTOR):
    k1 = torch.tensor([1.0, 4.0, 6.0, 4.0, 1.0])
    kernel = (torch.outer(k1, k1) / 256.0).reshape(1, 1, 5, 5)
    b, c, h, w = x.shape
    padded = F.pad(x.reshape(b * c, 1, h, w), [2, 2, 2, 2], mode="reflect")
    blurred = F.conv2d(padded, kernel).reshape(b, c, h, w)
    size = (int(h // factor), int(w // factor))
    return F.interpolate(blurred, size=size, mode="bilinear", align_corners=False)


class HandcraftedBlock(nn.Module):
    def forward(self, x):
        dx, dy = spatial_gradient(x)
        dxx, dxy = spatial_gradient(dx)
        _, dyy = spatial_gradient(dy)
        return torch.cat([dx, dy, dx ** 2, dy ** 2, dx * dy, dxy, dxy ** 2, dxx, dyy, dxx * dyy],
                         dim=1)


def conv_block(in_channels, out_channels=NUM_FILTERS):
    return nn.Sequential(nn.Conv2d(in_channels, out_channels, 5, 1, 2), nn.BatchNorm2d(out_channels),
                         nn.ReLU(inplace=True))


class LearnableBlock(nn.Module):
    def __init__(self):
        super().__init__()
        self.conv0 = conv_block(10)
        self.conv1 = conv_block(NUM_FILTERS)
        self.conv2 = conv_block(NUM_FILTERS)

    def forward(self, x):
        return self.conv2(self.conv1(self.conv0(x)))


class FeatureExtractor(nn.Module):
    def __init__(self):
        super().__init__()
        self.hc_block = HandcraftedBlock()
        self.lb_block = LearnableBlock()

    def forward(self, x):
        return self.lb_block(self.hc_block(x))


class KeyNet(nn.Module):
    def __init__(self):
        super().__init__()
        self.feature_extractor = FeatureExtractor()
        self.last_conv = nn.Sequential(nn.Conv2d(NUM_FILTERS * NUM_LEVELS, 1, 5, padding=2),
                                       nn.ReLU(inplace=True))

    def forward(self, x):
        h, w = x.shape[2], x.shape[3]
        feats = [self.feature_extractor(x)]
        for _ in range(1, NUM_LEVELS):
            x = custom_pyrdown(x)
            f = self.feature_extractor(x)
            feats.append(F.interpolate(f, size=(h, w), mode="bilinear", align_corners=False))
        return self.last_conv(torch.cat(feats, dim=1))


def read_gray(path):
    """8-bit grayscale from a PNG via torchvision-free decoding: use PIL if present, else raw."""
    try:
        from PIL import Image
    except ImportError:
        Image = None
    if path.endswith(".f32"):
        with open(path, "rb") as f:
            rows, cols = struct.unpack("<ii", f.read(8))
            return np.frombuffer(f.read(), dtype=np.float32).reshape(rows, cols).copy()
    if Image is None:
        sys.exit("PIL is missing: pass the image as .f32 (int32 rows, int32 cols, float32 data)")
    return np.asarray(Image.open(path).convert("L"), dtype=np.float32) / 255.0


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--weights", required=True, help="keynet_pytorch.pth")
    parser.add_argument("--image", required=True,
                        help="8-bit image (needs PIL) or .f32 float image in [0, 1]")
    parser.add_argument("--out", required=True, help="output score map (.bin, see above)")
    args = parser.parse_args()

    torch.set_num_threads(1)
    model = KeyNet()
    checkpoint = torch.load(args.weights, map_location="cpu")
    model.load_state_dict(checkpoint["state_dict"], strict=True)
    model.eval()

    image = read_gray(args.image)
    with torch.no_grad():
        score = model(torch.from_numpy(image)[None, None])[0, 0].numpy().astype(np.float32)
    with open(args.out, "wb") as f:
        f.write(struct.pack("<ii", score.shape[0], score.shape[1]))
        f.write(score.tobytes())
    print(f"score map {score.shape[1]}x{score.shape[0]}: min {score.min():.6g} "
          f"max {score.max():.6g} mean {score.mean():.6g}")


if __name__ == "__main__":
    main()
