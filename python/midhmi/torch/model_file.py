"""The midhmi model file: one safetensors file holding one or more networks.

Tensor names are ``<prefix>.<state_dict name>``; ``__metadata__["midhmi"]`` is
the JSON string

    {"format": 1,
     "networks": {prefix: {"type": ..., config...}, ...},
     "preprocessing": {...}, "window": {...}, "calibration": {...},
     "wrist": "relative" | "paper"}

Float tensors are stored F32, ``num_batches_tracked`` I64 (as PyTorch keeps
it). In the data buffer the 8-byte tensors come first, then the F32 ones, each
group in state_dict order, so that every tensor is naturally aligned.
"""

import json
from collections import OrderedDict

import numpy as np
import torch

from .adfnet import AdfNet
from .mcfnet import McfNet
from .stationarity_mlp import StationarityMlp
from .safetensors_io import align_order, read_safetensors, write_safetensors

__all__ = ["FORMAT", "NETWORK_TYPES", "ModelFileError", "expected_prefix",
           "model_metadata", "model_tensors", "save_model", "load_model",
           "load_model_file", "build_network"]

FORMAT = 1
NETWORK_TYPES = OrderedDict([
    ("adfnet", AdfNet),
    ("mcfnet", McfNet),
    ("stationarity_mlp", StationarityMlp),
])


class ModelFileError(ValueError):
    """A model file that does not match the contract."""


def expected_prefix(type_name, config):
    if type_name == "adfnet":
        return "adf"
    if type_name == "mcfnet":
        return "mcf." + str(config["gesture"])
    if type_name == "stationarity_mlp":
        return "zupt"
    raise ModelFileError("unknown network type %r" % type_name)


def _type_of(module):
    for name, cls in NETWORK_TYPES.items():
        if type(module) is cls:
            return name
    raise ModelFileError("not a midhmi network: %s" % type(module).__name__)


def build_network(entry):
    """Build a module (eval mode, float32) from a ``networks`` entry."""
    if not isinstance(entry, dict) or "type" not in entry:
        raise ModelFileError("network entry without \"type\": %r" % (entry,))
    type_name = entry["type"]
    if type_name not in NETWORK_TYPES:
        raise ModelFileError("unknown network type %r" % type_name)
    config = {k: v for k, v in entry.items() if k != "type"}
    try:
        module = NETWORK_TYPES[type_name](config)
    except (ValueError, TypeError) as e:
        raise ModelFileError(str(e))
    return module.eval()


def model_metadata(networks, preprocessing, window, calibration, wrist):
    """The ``midhmi`` metadata value (a dict) for ``networks`` (prefix -> module)."""
    nets = OrderedDict()
    for prefix, module in networks.items():
        type_name = _type_of(module)
        if prefix != expected_prefix(type_name, module.config):
            raise ModelFileError("a %s network must have prefix %r, got %r"
                                 % (type_name, expected_prefix(type_name, module.config), prefix))
        entry = OrderedDict([("type", type_name)])
        entry.update(module.config)
        nets[prefix] = entry
    meta = OrderedDict()
    meta["format"] = FORMAT
    meta["networks"] = nets
    meta["preprocessing"] = dict(preprocessing or {})
    if window is not None:
        meta["window"] = dict(window)
    if calibration is not None:
        meta["calibration"] = dict(calibration)
    if wrist is not None:
        if wrist not in ("relative", "paper"):
            raise ModelFileError("wrist must be \"relative\" or \"paper\", got %r" % (wrist,))
        meta["wrist"] = wrist
    return meta


def _file_array(name, t):
    t = t.detach().cpu()
    if t.is_floating_point():
        return t.to(torch.float32).numpy()
    if name.endswith("num_batches_tracked"):
        return t.to(torch.int64).numpy()
    raise ModelFileError("tensor %r has unsupported dtype %s" % (name, t.dtype))


def model_tensors(networks):
    """OrderedDict ``<prefix>.<name>`` -> numpy array, in state_dict order."""
    out = OrderedDict()
    for prefix, module in networks.items():
        for name, t in module.state_dict().items():
            out[prefix + "." + name] = _file_array(name, t)
    return out


def dumps_metadata(meta):
    return json.dumps(meta, separators=(",", ":"), ensure_ascii=True)


def save_model(path, networks, preprocessing=None, window=None, calibration=None,
               wrist=None, extra_tensors=None, extra_metadata=None):
    """Write ``networks`` (prefix -> AdfNet/McfNet/StationarityMlp) to ``path``.

    ``extra_tensors`` (name -> array) and ``extra_metadata`` (str -> str) are
    added as they are; a plain model file has neither.
    """
    meta = model_metadata(networks, preprocessing, window, calibration, wrist)
    tensors = model_tensors(networks)
    for name, value in (extra_tensors or {}).items():
        if name in tensors:
            raise ModelFileError("extra tensor %r collides with a network tensor" % name)
        if hasattr(value, "detach"):
            value = value.detach().cpu().numpy()
        tensors[name] = np.asarray(value)
    metadata = OrderedDict([("midhmi", dumps_metadata(meta))])
    for k, v in (extra_metadata or {}).items():
        if k == "midhmi":
            raise ModelFileError("extra metadata must not replace \"midhmi\"")
        metadata[k] = v
    return write_safetensors(path, align_order(tensors), metadata)


def _file_dtype_name(array):
    if array.dtype == np.float32:
        return "F32"
    if array.dtype == np.int64:
        return "I64"
    return str(array.dtype)


def load_model_file(path, allow_extra=False):
    """Read a model file; return ``(modules, meta, extra)``.

    ``modules``: OrderedDict prefix -> module (eval mode, float32), loaded with
    ``load_state_dict(strict=True)``; ``meta``: the parsed ``midhmi`` metadata;
    ``extra``: the tensors that belong to no network (only allowed with
    ``allow_extra=True``, e.g. the inputs and expected outputs of a fixture).
    Raises ModelFileError naming the first missing, extra, mis-shaped or
    wrongly typed tensor.
    """
    tensors, metadata = read_safetensors(path)
    if "midhmi" not in metadata:
        raise ModelFileError("no \"midhmi\" key in __metadata__")
    try:
        meta = json.loads(metadata["midhmi"], object_pairs_hook=OrderedDict)
    except json.JSONDecodeError as e:
        raise ModelFileError("midhmi metadata is not valid JSON: %s" % e)
    if not isinstance(meta, dict) or meta.get("format") != FORMAT:
        raise ModelFileError("unsupported midhmi format %r" % (meta.get("format") if isinstance(meta, dict) else meta,))
    nets = meta.get("networks")
    if not isinstance(nets, dict) or not nets:
        raise ModelFileError("midhmi metadata has no networks")

    modules = OrderedDict()
    claimed = set()
    for prefix, entry in nets.items():
        if (isinstance(entry, dict) and entry.get("type") == "mcfnet" and "gesture" not in entry
                and prefix.startswith("mcf.")):
            entry = OrderedDict(entry, gesture=prefix[len("mcf."):])
        module = build_network(entry)
        want = expected_prefix(entry["type"], module.config)
        if prefix != want:
            raise ModelFileError("a %s network must have prefix %r, got %r" % (entry["type"], want, prefix))
        state = OrderedDict()
        for name, ref in module.state_dict().items():
            full = prefix + "." + name
            if full not in tensors:
                raise ModelFileError("missing tensor %r" % full)
            arr = tensors[full]
            want_dtype = "F32" if ref.is_floating_point() else "I64"
            if _file_dtype_name(arr) != want_dtype:
                raise ModelFileError("tensor %r has dtype %s, expected %s" % (full, _file_dtype_name(arr), want_dtype))
            if tuple(arr.shape) != tuple(ref.shape):
                raise ModelFileError("tensor %r has shape %s, expected %s" % (full, list(arr.shape), list(ref.shape)))
            state[name] = torch.from_numpy(arr.copy())
            claimed.add(full)
        module.load_state_dict(state, strict=True)
        modules[prefix] = module.eval()

    extra = OrderedDict((k, v) for k, v in tensors.items() if k not in claimed)
    if extra and not allow_extra:
        raise ModelFileError("extra tensor %r" % next(iter(extra)))
    return modules, meta, extra


def load_model(path, allow_extra=False):
    """Read a model file; return OrderedDict prefix -> module (eval mode)."""
    return load_model_file(path, allow_extra=allow_extra)[0]
