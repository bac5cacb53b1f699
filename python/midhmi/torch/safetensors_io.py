"""Minimal safetensors reader and writer (struct + json + numpy).

File layout (https://github.com/huggingface/safetensors):

    u64 little-endian  header length n
    n bytes            JSON object, padded with spaces to a multiple of 8
    rest               raw little-endian tensor data

Each JSON entry except ``__metadata__`` is
``{"dtype": "F32", "shape": [...], "data_offsets": [begin, end]}`` with the
offsets relative to the start of the data buffer. ``__metadata__`` (optional)
maps strings to strings. The writer lays the tensors out in the order they are
given, back to back, and lists the header entries in the same order.
"""

import json
import struct
from collections import OrderedDict

import numpy as np

__all__ = ["DTYPES", "write_safetensors", "read_safetensors", "SafetensorsError",
           "align_order"]

# safetensors dtype name -> little-endian numpy dtype
DTYPES = OrderedDict([
    ("F64", np.dtype("<f8")),
    ("F32", np.dtype("<f4")),
    ("F16", np.dtype("<f2")),
    ("I64", np.dtype("<i8")),
    ("I32", np.dtype("<i4")),
    ("I16", np.dtype("<i2")),
    ("I8", np.dtype("i1")),
    ("U64", np.dtype("<u8")),
    ("U32", np.dtype("<u4")),
    ("U16", np.dtype("<u2")),
    ("U8", np.dtype("u1")),
    ("BOOL", np.dtype("?")),
])

_MAX_HEADER = 100 * 1024 * 1024


class SafetensorsError(ValueError):
    """A file that is not a well-formed safetensors file."""


def _dtype_name(array):
    for name, dt in DTYPES.items():
        if array.dtype.kind == dt.kind and array.dtype.itemsize == dt.itemsize:
            return name
    raise SafetensorsError("unsupported dtype %s" % array.dtype)


def _to_numpy(value):
    # Accept torch tensors without importing torch here.
    if hasattr(value, "detach") and hasattr(value, "cpu"):
        value = value.detach().cpu().numpy()
    return np.asarray(value)


def align_order(tensors):
    """Return the items of ``tensors`` reordered so that every tensor is
    naturally aligned in the data buffer: widest element size first, the
    relative order kept within one element size (a stable sort)."""
    items = [(k, _to_numpy(v)) for k, v in tensors.items()]
    items.sort(key=lambda kv: -kv[1].dtype.itemsize)
    return OrderedDict(items)


def write_safetensors(path, tensors, metadata=None):
    """Write ``tensors`` (an ordered mapping name -> array/tensor) to ``path``.

    ``metadata``: optional mapping str -> str stored as ``__metadata__``.
    Returns the number of bytes written.
    """
    header = OrderedDict()
    if metadata is not None:
        md = OrderedDict()
        for k, v in metadata.items():
            if not isinstance(k, str) or not isinstance(v, str):
                raise SafetensorsError("__metadata__ must map str to str")
            md[k] = v
        header["__metadata__"] = md
    chunks = []
    offset = 0
    for name, value in tensors.items():
        if not isinstance(name, str) or name == "__metadata__":
            raise SafetensorsError("invalid tensor name %r" % (name,))
        if name in header:
            raise SafetensorsError("duplicate tensor name %r" % name)
        array = _to_numpy(value)
        dname = _dtype_name(array)
        data = np.ascontiguousarray(array, dtype=DTYPES[dname]).tobytes()
        header[name] = OrderedDict([
            ("dtype", dname),
            ("shape", [int(d) for d in array.shape]),
            ("data_offsets", [offset, offset + len(data)]),
        ])
        chunks.append(data)
        offset += len(data)
    text = json.dumps(header, separators=(",", ":"), ensure_ascii=True).encode("ascii")
    text += b" " * (-len(text) % 8)
    with open(path, "wb") as f:
        f.write(struct.pack("<Q", len(text)))
        f.write(text)
        for data in chunks:
            f.write(data)
    return 8 + len(text) + offset


def _no_duplicates(pairs):
    out = OrderedDict()
    for k, v in pairs:
        if k in out:
            raise SafetensorsError("duplicate key %r in header" % k)
        out[k] = v
    return out


def read_safetensors(path):
    """Read ``path``; return ``(tensors, metadata)``.

    ``tensors`` is an OrderedDict name -> numpy array (a copy, native byte
    order), in header order; ``metadata`` the ``__metadata__`` dict (empty if
    absent). Raises SafetensorsError on any inconsistency; never reads outside
    the file.
    """
    with open(path, "rb") as f:
        blob = f.read()
    if len(blob) < 8:
        raise SafetensorsError("file shorter than the 8-byte header length")
    (n,) = struct.unpack("<Q", blob[:8])
    if n > _MAX_HEADER or n > len(blob) - 8:
        raise SafetensorsError("header length %d exceeds the file" % n)
    try:
        header = json.loads(blob[8:8 + n].decode("utf-8"), object_pairs_hook=_no_duplicates)
    except (UnicodeDecodeError, json.JSONDecodeError) as e:
        raise SafetensorsError("header is not valid JSON: %s" % e)
    if not isinstance(header, dict):
        raise SafetensorsError("header is not a JSON object")
    data = memoryview(blob)[8 + n:]
    metadata = header.pop("__metadata__", None) or OrderedDict()
    if not isinstance(metadata, dict) or not all(
            isinstance(k, str) and isinstance(v, str) for k, v in metadata.items()):
        raise SafetensorsError("__metadata__ must map str to str")
    tensors = OrderedDict()
    ranges = []
    for name, info in header.items():
        if not isinstance(info, dict) or set(info) != {"dtype", "shape", "data_offsets"}:
            raise SafetensorsError("tensor %r: entry must have dtype, shape, data_offsets" % name)
        dname = info["dtype"]
        if dname not in DTYPES:
            raise SafetensorsError("tensor %r: unsupported dtype %r" % (name, dname))
        shape = info["shape"]
        offs = info["data_offsets"]
        if (not isinstance(shape, list) or not all(isinstance(d, int) and d >= 0 for d in shape)):
            raise SafetensorsError("tensor %r: bad shape %r" % (name, shape))
        if (not isinstance(offs, list) or len(offs) != 2
                or not all(isinstance(o, int) for o in offs)):
            raise SafetensorsError("tensor %r: bad data_offsets %r" % (name, offs))
        begin, end = offs
        dt = DTYPES[dname]
        count = 1
        for d in shape:
            count *= d
        if not (0 <= begin <= end <= len(data)):
            raise SafetensorsError("tensor %r: data_offsets %r outside the data buffer" % (name, offs))
        if end - begin != count * dt.itemsize:
            raise SafetensorsError("tensor %r: %d bytes for shape %r %s" % (name, end - begin, shape, dname))
        array = np.frombuffer(data[begin:end], dtype=dt).reshape(shape)
        tensors[name] = array.astype(dt.newbyteorder("="), copy=True)
        ranges.append((begin, end, name))
    ranges.sort()
    pos = 0
    for begin, end, name in ranges:
        if begin != pos:
            raise SafetensorsError("tensor %r: data buffer has a gap or overlap at %d" % (name, pos))
        pos = end
    if pos != len(data):
        raise SafetensorsError("data buffer has %d trailing bytes" % (len(data) - pos))
    return tensors, metadata
