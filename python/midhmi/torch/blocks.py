"""Building blocks of the model contract (shared/spec/models.md).

Attribute names are the contract's tensor names; every Conv1d and Linear has
a bias (PyTorch's default).
"""

import torch
from torch import nn
import torch.nn.functional as F

__all__ = ["ResBlock", "FE", "ChannelAttention", "TemporalAttention",
           "canonical_quaternions", "BN_EPS", "BN_MOMENTUM"]

BN_EPS = 1e-5
BN_MOMENTUM = 0.1


def _check_odd(name, k):
    if not isinstance(k, int) or k < 1 or k % 2 == 0:
        # With an even kernel Conv1d(padding=k//2) returns T+1 samples and the
        # residual sum / attention product no longer lines up.
        raise ValueError("%s must be a positive odd integer, got %r" % (name, k))


class ResBlock(nn.Module):
    """y = relu(bn1(conv1(x))); y = bn2(conv2(y)); return relu(x + y)."""

    def __init__(self, channels, kernel):
        super().__init__()
        _check_odd("kernel", kernel)
        c = channels
        self.conv1 = nn.Conv1d(c, c, kernel, padding=kernel // 2)
        self.bn1 = nn.BatchNorm1d(c, eps=BN_EPS, momentum=BN_MOMENTUM)
        self.conv2 = nn.Conv1d(c, c, kernel, padding=kernel // 2)
        self.bn2 = nn.BatchNorm1d(c, eps=BN_EPS, momentum=BN_MOMENTUM)

    def forward(self, x):
        y = F.relu(self.bn1(self.conv1(x)))
        y = self.bn2(self.conv2(y))
        return F.relu(x + y)


class FE(nn.Module):
    """Sequential ResBlocks named blocks.0 ... blocks.{n-1}; preserves C x T."""

    def __init__(self, channels, kernel, blocks):
        super().__init__()
        if blocks < 1:
            raise ValueError("fe_blocks must be >= 1")
        self.blocks = nn.Sequential(*[ResBlock(channels, kernel) for _ in range(blocks)])

    def forward(self, x):
        return self.blocks(x)


class ChannelAttention(nn.Module):
    """a = sigmoid(dec(relu(enc(mean_T f)))); return f * a."""

    def __init__(self, channels, reduction):
        super().__init__()
        hidden = max(1, channels // reduction)
        self.enc = nn.Linear(channels, hidden)
        self.dec = nn.Linear(hidden, channels)

    def forward(self, f):
        z = f.mean(dim=2)
        a = torch.sigmoid(self.dec(F.relu(self.enc(z))))
        return f * a[:, :, None]


class TemporalAttention(nn.Module):
    """a = sigmoid(conv(mean_C f)); return f * a + f."""

    def __init__(self, kernel):
        super().__init__()
        _check_odd("temporal_kernel", kernel)
        self.conv = nn.Conv1d(1, 1, kernel, padding=kernel // 2)

    def forward(self, f):
        d = f.mean(dim=1, keepdim=True)
        a = torch.sigmoid(self.conv(d))
        return f * a + f


def canonical_quaternions(q):
    """Sign-canonical quaternions: for every time step, the 4 channels of each
    quaternion (w, x, y, z; w first) are multiplied by -1 where w < 0.

    ``q``: [..., Ci, T] with Ci a multiple of 4 (quaternion g occupies channels
    4g..4g+3). w == 0 (either sign of zero) is left unchanged.
    """
    ci, t = q.shape[-2], q.shape[-1]
    if ci % 4 != 0:
        raise ValueError("quaternion channels must be a multiple of 4, got %d" % ci)
    g = q.reshape(q.shape[:-2] + (ci // 4, 4, t))
    w = g[..., 0:1, :]
    sign = torch.where(w < 0, -torch.ones_like(w), torch.ones_like(w))
    return (g * sign).reshape(q.shape)


def complete_config(kind, defaults, config, required=()):
    """Merge ``config`` over ``defaults``; reject unknown keys and a missing
    ``required`` key. Returns a new dict in the defaults' key order."""
    config = dict(config or {})
    config.pop("type", None)
    unknown = [k for k in config if k not in defaults]
    if unknown:
        raise ValueError("%s config: unknown key(s) %s" % (kind, ", ".join(sorted(unknown))))
    for k in required:
        if config.get(k, defaults[k]) is None:
            raise ValueError("%s config: %r is required" % (kind, k))
    out = {}
    for k, v in defaults.items():
        out[k] = config.get(k, v)
    return out
