"""PyTorch modules of the midhmi model contract (shared/spec/models.md).

The modules' state_dict names are the contract's tensor names, so a model
trained here loads into the C++ library, and a midhmi model file loads here
with ``load_state_dict(strict=True)``.
"""

from .blocks import (FE, ChannelAttention, ResBlock, TemporalAttention,
                     canonical_quaternions)
from .adfnet import AdfNet
from .mcfnet import McfNet
from .stationarity_mlp import StationarityMlp
from .safetensors_io import read_safetensors, write_safetensors
from .model_file import load_model, load_model_file, save_model

__all__ = ["ResBlock", "FE", "ChannelAttention", "TemporalAttention",
           "canonical_quaternions", "AdfNet", "McfNet", "StationarityMlp",
           "read_safetensors", "write_safetensors", "save_model", "load_model",
           "load_model_file"]
