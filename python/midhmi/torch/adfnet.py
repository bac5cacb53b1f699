"""ADF-Net (grasp gesture), contract prefix ``adf``."""

import torch
from torch import nn
import torch.nn.functional as F

from .blocks import FE, ChannelAttention, canonical_quaternions, complete_config

__all__ = ["AdfNet", "EmgNorm", "ADF_DEFAULTS", "ADF_FUSIONS"]

ADF_FUSIONS = ("dual", "data", "feature", "emg_only")

# Contract defaults; "classes" has no default.
ADF_DEFAULTS = {
    "emg_channels": 64,
    "quat_channels": 4,
    "classes": None,
    "kernel": 5,
    "fe_blocks": 2,
    "attention": True,
    "reduction": 4,
    "hidden": 128,
    "fusion": "dual",
}


class EmgNorm(nn.Module):
    """Per-channel min-max normalisation: s' = (s - min) / (max - min)."""

    def __init__(self, channels):
        super().__init__()
        self.register_buffer("emg_min", torch.zeros(channels))
        self.register_buffer("emg_max", torch.ones(channels))

    def normalise(self, s):
        # s: [..., Cs, T]
        lo = self.emg_min[:, None]
        hi = self.emg_max[:, None]
        return (s - lo) / (hi - lo)


class AdfNet(nn.Module):
    """forward(emg [N, Cs, T] raw, quat [N, Ci, T]) -> logits [N, len(classes)].

    ``quat`` may be None for fusion "emg_only". ``dropout`` (training only,
    not part of the file) sits before fc2.
    """

    TYPE = "adfnet"

    def __init__(self, config, dropout=0.0):
        super().__init__()
        cfg = complete_config("adfnet", ADF_DEFAULTS, config, required=("classes",))
        if cfg["fusion"] not in ADF_FUSIONS:
            raise ValueError("adfnet fusion must be one of %s, got %r" % (ADF_FUSIONS, cfg["fusion"]))
        if not isinstance(cfg["attention"], bool):
            raise ValueError("adfnet attention must be a boolean")
        cfg["classes"] = [str(c) for c in cfg["classes"]]
        if len(cfg["classes"]) < 2:
            raise ValueError("adfnet classes needs at least two names")
        self.config = cfg
        cs, ci, k, nb = cfg["emg_channels"], cfg["quat_channels"], cfg["kernel"], cfg["fe_blocks"]
        r, fusion, att = cfg["reduction"], cfg["fusion"], cfg["attention"]
        c = cs + ci
        if ci != 4:
            raise ValueError("adfnet quat_channels must be 4 (one quaternion, w x y z)")

        self.norm = EmgNorm(cs)
        if fusion in ("dual", "data"):
            self.fe_data = FE(c, k, nb)
            if att:
                self.att_data = ChannelAttention(c, r)
        if fusion in ("dual", "feature"):
            self.fe_emg = FE(cs, k, nb)
            self.fe_quat = FE(ci, k, nb)
            if att:
                self.att_feat = ChannelAttention(c, r)
        if fusion == "emg_only":
            self.fe_emg = FE(cs, k, nb)
            if att:
                self.att_emg = ChannelAttention(cs, r)
        if fusion == "dual":
            self.fusion_weight = nn.Parameter(torch.tensor([0.5, 0.5]))
        cf = cs if fusion == "emg_only" else c
        self.fc1 = nn.Linear(cf, cfg["hidden"])
        self.dropout = nn.Dropout(dropout)
        self.fc2 = nn.Linear(cfg["hidden"], len(cfg["classes"]))

    @property
    def classes(self):
        return list(self.config["classes"])

    def features(self, emg, quat=None):
        """The fused feature map f [N, Cf, T]."""
        cfg = self.config
        s = self.norm.normalise(emg)
        fusion, att = cfg["fusion"], cfg["attention"]
        if fusion == "emg_only":
            f = self.fe_emg(s)
            return self.att_emg(f) if att else f
        q = canonical_quaternions(quat)
        if fusion in ("dual", "data"):
            fd = self.fe_data(torch.cat([s, q], dim=1))
            if att:
                fd = self.att_data(fd)
        if fusion in ("dual", "feature"):
            ff = torch.cat([self.fe_emg(s), self.fe_quat(q)], dim=1)
            if att:
                ff = self.att_feat(ff)
        if fusion == "dual":
            return self.fusion_weight[0] * fd + self.fusion_weight[1] * ff
        return fd if fusion == "data" else ff

    def forward(self, emg, quat=None):
        f = self.features(emg, quat)
        h = F.relu(self.fc1(f.mean(dim=2)))
        return self.fc2(self.dropout(h))
