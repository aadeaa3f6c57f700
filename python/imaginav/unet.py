"""The imagination U-Net exactly as lib/imagination/network_torch.h defines it.

Same modules and names (inc, d1..d4, u1..u4 of (3x3 conv without bias, batch norm, ReLU) x 2,
outc a 1x1 conv), same max pooling, bilinear x2 upsampling with aligned corners, padding to the
skip's size and concatenation [skip, up]. Its state_dict() has the names and shapes of
`imaginav-model export`'s state dict, so either loads into the other.

Input: n x 5 x S x S one-hot cell labels (channel = label: 0 unknown, 1 free, 2 wall, 3 chair,
4 table), rows y upward and columns x, as the project's grids. Output: n x 1 x S x S logits.
"""
import torch
import torch.nn as nn
import torch.nn.functional as F

CHANNELS = 5


class DoubleConv(nn.Module):
    def __init__(self, cin, cout):
        super().__init__()
        self.c1 = nn.Conv2d(cin, cout, 3, padding=1, bias=False)
        self.b1 = nn.BatchNorm2d(cout)
        self.c2 = nn.Conv2d(cout, cout, 3, padding=1, bias=False)
        self.b2 = nn.BatchNorm2d(cout)

    def forward(self, x):
        x = F.relu(self.b1(self.c1(x)))
        return F.relu(self.b2(self.c2(x)))


class UNet(nn.Module):
    def __init__(self, in_channels=CHANNELS, base=32):
        super().__init__()
        b = base
        self.inc = DoubleConv(in_channels, b)
        self.d1 = DoubleConv(b, 2 * b)
        self.d2 = DoubleConv(2 * b, 4 * b)
        self.d3 = DoubleConv(4 * b, 8 * b)
        self.d4 = DoubleConv(8 * b, 8 * b)
        self.u1 = DoubleConv(16 * b, 4 * b)
        self.u2 = DoubleConv(8 * b, 2 * b)
        self.u3 = DoubleConv(4 * b, b)
        self.u4 = DoubleConv(2 * b, b)
        self.outc = nn.Conv2d(b, 1, 1)

    @staticmethod
    def up(x, skip):
        u = F.interpolate(x, size=(x.shape[2] * 2, x.shape[3] * 2), mode="bilinear",
                          align_corners=True)
        dy, dx = skip.shape[2] - u.shape[2], skip.shape[3] - u.shape[3]
        if dy or dx:
            u = F.pad(u, (dx // 2, dx - dx // 2, dy // 2, dy - dy // 2))
        return torch.cat([skip, u], 1)

    def forward(self, x):  # logits
        x1 = self.inc(x)
        x2 = self.d1(F.max_pool2d(x1, 2))
        x3 = self.d2(F.max_pool2d(x2, 2))
        x4 = self.d3(F.max_pool2d(x3, 2))
        x5 = self.d4(F.max_pool2d(x4, 2))
        y = self.u1(self.up(x5, x4))
        y = self.u2(self.up(y, x3))
        y = self.u3(self.up(y, x2))
        y = self.u4(self.up(y, x1))
        return self.outc(y)


def one_hot(labels):
    """uint8 labels n x S x S -> float n x 5 x S x S."""
    t = torch.as_tensor(labels).long()
    return F.one_hot(t, CHANNELS).permute(0, 3, 1, 2).float().contiguous()


def w_alpha_loss(logits, gt, hits, pool=31):
    """The weighted BCE of imaginav-train: W_alpha on truth cells (alpha = cells / truth cells,
    at most 30), gamma on cells within pool/2 of an observed object hit (at most 10)."""
    d = F.max_pool2d(hits, pool, 1, pool // 2)
    cells = float(gt.numel())
    pos_gt, pos_d = float(gt.sum()), float((d > 0).sum())
    alpha = min(cells / pos_gt, 30.0) if pos_gt > 0 else 30.0
    gamma = min(cells / pos_d, 10.0) if pos_d > 0 else 10.0
    w = 1.0 + (alpha - 1.0) * (gt > 0).float() + (gamma - 1.0) * (d > 0).float()
    return F.binary_cross_entropy_with_logits(logits, gt, w)


def centre_crop(t, size):
    w = t.shape[-1]
    if w == size:
        return t
    o = (w - size) // 2
    return t[..., o:o + size, o:o + size]
