"""MCF-Net (grasp force), contract prefix ``mcf.<gesture>``."""

import torch
from torch import nn
import torch.nn.functional as F

from .blocks import FE, TemporalAttention, canonical_quaternions, complete_config

__all__ = ["McfNet", "McfNorm", "MCF_DEFAULTS", "MCF_FUSIONS"]

MCF_FUSIONS = ("dual", "emg_only")

# Contract defaults; "gesture" has no default.
MCF_DEFAULTS = {
    "gesture": None,
    "emg_channels": 64,
    "quat_channels": 4,
    "kernel": 5,
    "fe_blocks": 2,
    "attention": True,
    "temporal_kernel": 7,
    "lstm_hidden": 64,
    "fusion": "dual",
}


class McfNorm(nn.Module):
    """sEMG min-max buffers and the force output scaling (newtons)."""

    def __init__(self, channels):
        super().__init__()
        self.register_buffer("emg_min", torch.zeros(channels))
        self.register_buffer("emg_max", torch.ones(channels))
        self.register_buffer("force_scale", torch.ones(1))
        self.register_buffer("force_offset", torch.zeros(1))

    def normalise(self, s):
        lo = self.emg_min[:, None]
        hi = self.emg_max[:, None]
        return (s - lo) / (hi - lo)


class McfNet(nn.Module):
    """forward(emg [N, L, Cs, T] raw, quat [N, L, Ci, T], state=None)
    -> (force [N, L] newtons, (h [N, H], c [N, H])).

    ``state``: None (zeros) or (h0, c0), each [N, H] (or PyTorch's [1, N, H]).
    The returned state continues the sequence in a later call. ``quat`` may be
    None for fusion "emg_only".
    """

    TYPE = "mcfnet"

    def __init__(self, config):
        super().__init__()
        cfg = complete_config("mcfnet", MCF_DEFAULTS, config, required=("gesture",))
        if cfg["fusion"] not in MCF_FUSIONS:
            raise ValueError("mcfnet fusion must be one of %s, got %r" % (MCF_FUSIONS, cfg["fusion"]))
        if not isinstance(cfg["attention"], bool):
            raise ValueError("mcfnet attention must be a boolean")
        cfg["gesture"] = str(cfg["gesture"])
        self.config = cfg
        cs, ci, k, nb = cfg["emg_channels"], cfg["quat_channels"], cfg["kernel"], cfg["fe_blocks"]
        dual = cfg["fusion"] == "dual"
        if ci != 4:
            raise ValueError("mcfnet quat_channels must be 4 (one quaternion, w x y z)")
        c = cs + ci if dual else cs

        self.norm = McfNorm(cs)
        self.fe_emg = FE(cs, k, nb)
        if dual:
            self.fe_quat = FE(ci, k, nb)
        if cfg["attention"]:
            self.tatt_emg = TemporalAttention(cfg["temporal_kernel"])
            if dual:
                self.tatt_quat = TemporalAttention(cfg["temporal_kernel"])
        self.fuse1 = nn.Conv1d(c, c, k, padding=k // 2)
        self.fuse2 = nn.Conv1d(c, c, k, padding=k // 2)
        self.lstm = nn.LSTM(c, cfg["lstm_hidden"], num_layers=1, batch_first=True)
        self.out = nn.Linear(cfg["lstm_hidden"], 1)

    @property
    def gesture(self):
        return self.config["gesture"]

    def window_features(self, emg, quat=None):
        """z for a batch of single windows: emg [M, Cs, T] -> [M, C]."""
        cfg = self.config
        f = self.fe_emg(self.norm.normalise(emg))
        if cfg["attention"]:
            f = self.tatt_emg(f)
        if cfg["fusion"] == "dual":
            g = self.fe_quat(canonical_quaternions(quat))
            if cfg["attention"]:
                g = self.tatt_quat(g)
            f = torch.cat([f, g], dim=1)
        return F.relu(self.fuse2(F.relu(self.fuse1(f)))).mean(dim=2)

    def forward(self, emg, quat=None, state=None):
        n, l = emg.shape[0], emg.shape[1]
        z = self.window_features(
            emg.reshape((n * l,) + tuple(emg.shape[2:])),
            None if quat is None else quat.reshape((n * l,) + tuple(quat.shape[2:])))
        z = z.reshape(n, l, -1)
        if state is None:
            hs, (h, c) = self.lstm(z)
        else:
            h0, c0 = state
            if h0.dim() == 2:
                h0, c0 = h0.unsqueeze(0), c0.unsqueeze(0)
            hs, (h, c) = self.lstm(z, (h0, c0))
        force = self.out(hs).squeeze(-1) * self.norm.force_scale + self.norm.force_offset
        return force, (h[0], c[0])
