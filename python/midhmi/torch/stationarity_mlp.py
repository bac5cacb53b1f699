"""Stationarity MLP (Soft ZUPT), contract prefix ``zupt``."""

import torch
from torch import nn
import torch.nn.functional as F

from .blocks import complete_config

__all__ = ["StationarityMlp", "ImuNorm", "IMU_FEATURES"]

IMU_FEATURES = 36


class ImuNorm(nn.Module):
    """Standardisation buffers: x' = (x - mean) / std."""

    def __init__(self, features=IMU_FEATURES):
        super().__init__()
        self.register_buffer("mean", torch.zeros(features))
        self.register_buffer("std", torch.ones(features))

    def normalise(self, x):
        return (x - self.mean) / self.std


class StationarityMlp(nn.Module):
    """forward(imu [N, 36]) -> logits [N, 2]; argmax 1 = stationary, 0 = moving.

    imu = [a(t), w(t), a(t-1), w(t-1), ..., a(t-5), w(t-5)], newest first,
    a in m/s^2 and w in rad/s, hand frame.
    """

    TYPE = "stationarity_mlp"

    def __init__(self, config=None):
        super().__init__()
        self.config = complete_config("stationarity_mlp", {}, config)
        self.norm = ImuNorm(IMU_FEATURES)
        self.fc1 = nn.Linear(IMU_FEATURES, 64)
        self.fc2 = nn.Linear(64, 128)
        self.fc3 = nn.Linear(128, 64)
        self.fc4 = nn.Linear(64, 2)

    def forward(self, imu):
        x = self.norm.normalise(imu)
        x = F.relu(self.fc1(x))
        x = F.relu(self.fc2(x))
        x = F.relu(self.fc3(x))
        return self.fc4(x)
