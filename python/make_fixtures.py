#!/usr/bin/python3
"""Write the PyTorch reference fixtures of tests/fixtures/.

    /usr/bin/python3 python/make_fixtures.py [--out DIR]

Every fixture is a safetensors file with
  - the parameters under their state_dict names (F32; num_batches_tracked I64),
    with the network prefix for network fixtures;
  - inputs ``input.<name>`` (F32);
  - expected outputs ``expected.f32.<name>`` (F32, PyTorch in float32) and
    ``expected.f64.<name>`` (F64, the same module cast with .double(), fed the
    same F32 inputs cast to double);
  - ``__metadata__["fixture"]``: JSON describing the fixture; network fixtures
    also carry ``__metadata__["midhmi"]`` and so are model files too.
Each fixture draws from its own seed (derived from its name), so the files do
not depend on each other and the output is byte-identical from run to run.
"""

import argparse
import copy
import json
import math
import os
import sys
import zlib
from collections import OrderedDict

import numpy as np
import torch
from torch import nn

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)

from midhmi.torch.blocks import FE, ChannelAttention, ResBlock, TemporalAttention  # noqa: E402
from midhmi.torch.adfnet import AdfNet  # noqa: E402
from midhmi.torch.mcfnet import McfNet  # noqa: E402
from midhmi.torch.stationarity_mlp import StationarityMlp  # noqa: E402
from midhmi.torch.safetensors_io import align_order, read_safetensors, write_safetensors  # noqa: E402
from midhmi.torch.model_file import load_model_file, save_model  # noqa: E402

CLASSES = ["Re", "CG", "SG", "LG", "HG", "PP", "TP", "LP"]
SMALL = {"emg_channels": 8, "quat_channels": 4, "kernel": 5, "fe_blocks": 2}
SMALL_WINDOW = OrderedDict([("rate_hz", 2000), ("length", 15), ("step", 8)])
FULL_WINDOW = OrderedDict([("rate_hz", 2000), ("length", 150), ("step", 75)])
CALIBRATION = OrderedDict([("q_offset", [1, 0, 0, 0])])
WRIST = "relative"


def dumps(obj):
    return json.dumps(obj, separators=(",", ":"), ensure_ascii=True)


def seed(name):
    s = zlib.crc32(name.encode("ascii")) & 0x7FFFFFFF
    torch.manual_seed(s)
    np.random.seed(s)


def uniform(shape, lo, hi):
    return torch.rand(shape) * (hi - lo) + lo


@torch.no_grad()
def randomize(module):
    """Non-trivial parameters: random weights and biases, random BatchNorm
    affine parameters and running statistics."""
    for m in module.modules():
        if isinstance(m, (nn.Conv1d, nn.Linear)):
            fan_in = m.weight[0].numel()
            b = math.sqrt(3.0 / fan_in)           # variance 1 / fan_in
            m.weight.copy_(uniform(m.weight.shape, -b, b))
            if m.bias is not None:
                m.bias.copy_(uniform(m.bias.shape, -0.3, 0.3))
        elif isinstance(m, nn.BatchNorm1d):
            m.weight.copy_(uniform(m.weight.shape, 0.5, 1.5))
            m.bias.copy_(torch.randn(m.bias.shape) * 0.3)
            m.running_mean.copy_(torch.randn(m.running_mean.shape) * 0.5)
            m.running_var.copy_(uniform(m.running_var.shape, 0.5, 2.0))
            m.num_batches_tracked.fill_(int(torch.randint(1, 1000, (1,))))
        elif isinstance(m, nn.LSTM):
            k = 2.0 / math.sqrt(m.hidden_size)
            for p in m.parameters():
                p.copy_(uniform(p.shape, -k, k))
    return module.eval()


def f32(t):
    return t.detach().to(torch.float32).contiguous().numpy()


def f64(t):
    return t.detach().to(torch.float64).contiguous().numpy()


def run_both(module, fn, inputs):
    """Evaluate ``fn(module, **inputs)`` in float32 and float64.
    Returns (out32, out64): dicts name -> tensor."""
    with torch.no_grad():
        out32 = fn(module, **inputs)
        m64 = copy.deepcopy(module).double()
        in64 = {k: (None if v is None else v.double()) for k, v in inputs.items()}
        out64 = fn(m64, **in64)
    return out32, out64


def io_tensors(inputs, out32, out64):
    t = OrderedDict()
    for k, v in inputs.items():
        t["input." + k] = f32(v)
    for k, v in out32.items():
        t["expected.f32." + k] = f32(v)
    for k, v in out64.items():
        t["expected.f64." + k] = f64(v)
    return t


def param_tensors(module, prefix=""):
    t = OrderedDict()
    for k, v in module.state_dict().items():
        v = v.detach()
        t[prefix + k] = f32(v) if v.is_floating_point() else v.to(torch.int64).numpy()
    return t


class FixtureDir:
    """The folder the fixtures go to, and the names written so far."""

    def __init__(self, out):
        self.out = out
        self.files = []

    def path(self, name):
        return os.path.join(self.out, name + ".safetensors")


class Writer(FixtureDir):
    def layer(self, name, module, fn, inputs, info):
        out32, out64 = run_both(module, fn, inputs)
        tensors = param_tensors(module)
        tensors.update(io_tensors(inputs, out32, out64))
        write_safetensors(self.path(name), align_order(tensors), OrderedDict([("fixture", dumps(info))]))
        self._check_layer(name, tensors)
        self._report(name, out32, out64)

    def network(self, name, prefix, module, fn, inputs, info, window):
        out32, out64 = run_both(module, fn, inputs)
        extra = io_tensors(inputs, out32, out64)
        save_model(self.path(name), {prefix: module}, {}, window, CALIBRATION, WRIST,
                   extra_tensors=extra, extra_metadata=OrderedDict([("fixture", dumps(info))]))
        # The file reloads as a model file and reproduces the float32 outputs.
        modules, _, got = load_model_file(self.path(name), allow_extra=True)
        ins = {k[len("input."):]: torch.from_numpy(v) for k, v in got.items() if k.startswith("input.")}
        with torch.no_grad():
            again = fn(modules[prefix], **ins)
        for k, v in again.items():
            assert np.array_equal(f32(v), got["expected.f32." + k]), (name, k)
        self._report(name, out32, out64)

    def _check_layer(self, name, tensors):
        back, _ = read_safetensors(self.path(name))
        assert list(back) == list(align_order(tensors)), name
        for k, v in tensors.items():
            assert back[k].dtype == v.dtype and np.array_equal(back[k], v), (name, k)

    def _report(self, name, out32, out64):
        self.files.append(name)
        worst = 0.0
        scale = 0.0
        for k in out32:
            a = out32[k].double()
            b = out64[k]
            worst = max(worst, float((a - b).abs().max()))
            scale = max(scale, float(b.abs().max()))
        size = os.path.getsize(self.path(name))
        print("%-40s %9d B  max|out| %9.3g  max|f32-f64| %9.2g" % (name, size, scale, worst))


# ---------------------------------------------------------------- inputs

def random_quaternions(shape_nt):
    """Unit quaternions [..., 4, T] from [..., T]; about half with w < 0."""
    q = torch.randn(tuple(shape_nt) + (4,))
    q = q / q.norm(dim=-1, keepdim=True)
    want_neg = torch.rand(tuple(shape_nt)) < 0.5
    sign = torch.where((q[..., 0] < 0) == want_neg, 1.0, -1.0)
    q = q * sign[..., None]
    return q.movedim(-1, -2).contiguous()


def emg_bounds(cs):
    lo = uniform((cs,), -50.0, 0.0)
    hi = lo + uniform((cs,), 50.0, 150.0)
    return lo, hi


def raw_emg(lo, hi, shape):
    """Raw sEMG in the units of lo/hi, about 15 % of it outside [lo, hi]."""
    u = uniform(shape, -0.2, 1.2)
    return lo[:, None] + (hi - lo)[:, None] * u


# ---------------------------------------------------------------- layers

def one_input_layer(w, name, make, x_shape, info):
    """A layer fixture of one input x and one output y: the layer that
    ``make()`` builds, with random parameters, and a random x of
    ``x_shape``, all drawn from the fixture's own seed (the layer is built
    after seeding: PyTorch's initialisation draws from it too)."""
    seed(name)
    m = randomize(make())
    x = torch.randn(x_shape)
    w.layer(name, m, lambda m, x: {"y": m(x)}, {"x": x}, info)


def conv1d_fixtures(w):
    for cin, cout, k, t in [(4, 8, 3, 15), (8, 4, 4, 15), (68, 68, 5, 150), (64, 64, 5, 150),
                            (4, 4, 5, 1), (8, 8, 7, 15), (68, 68, 4, 1)]:
        name = "conv1d_%d_%d_k%d_T%d" % (cin, cout, k, t)
        one_input_layer(w, name, lambda: nn.Conv1d(cin, cout, k, padding=k // 2), (2, cin, t),
                        OrderedDict([("layer", "conv1d"), ("in_channels", cin), ("out_channels", cout),
                                     ("kernel", k), ("padding", k // 2), ("T", t),
                                     ("T_out", t + 2 * (k // 2) - k + 1), ("N", 2)]))


def batchnorm_fixtures(w):
    for c, t in [(8, 15), (68, 15)]:
        name = "batchnorm1d_%d_T%d" % (c, t)
        one_input_layer(w, name, lambda: nn.BatchNorm1d(c, eps=1e-5, momentum=0.1), (2, c, t),
                        OrderedDict([("layer", "batchnorm1d"), ("channels", c), ("eps", 1e-5), ("T", t), ("N", 2)]))


def linear_fixtures(w):
    for fin, fout in [(68, 128), (128, 8), (36, 64)]:
        name = "linear_%d_%d" % (fin, fout)
        one_input_layer(w, name, lambda: nn.Linear(fin, fout), (2, fin),
                        OrderedDict([("layer", "linear"), ("in_features", fin), ("out_features", fout), ("N", 2)]))


def block_fixtures(w):
    for c, k, t in [(8, 5, 15), (68, 5, 150), (4, 3, 1)]:
        name = "resblock_%d_k%d_T%d" % (c, k, t)
        one_input_layer(w, name, lambda: ResBlock(c, k), (2, c, t),
                        OrderedDict([("layer", "resblock"), ("channels", c), ("kernel", k), ("T", t), ("N", 2)]))
    for c, k, b, t in [(8, 5, 2, 15), (64, 5, 2, 150)]:
        name = "fe_%d_k%d_b%d_T%d" % (c, k, b, t)
        one_input_layer(w, name, lambda: FE(c, k, b), (2, c, t),
                        OrderedDict([("layer", "fe"), ("channels", c), ("kernel", k), ("blocks", b), ("T", t),
                                     ("N", 2)]))
    for c, r, t in [(68, 4, 150), (8, 4, 15), (4, 4, 1)]:
        name = "channel_attention_%d_r%d_T%d" % (c, r, t)
        one_input_layer(w, name, lambda: ChannelAttention(c, r), (2, c, t),
                        OrderedDict([("layer", "channel_attention"), ("channels", c), ("reduction", r),
                                     ("hidden", max(1, c // r)), ("T", t), ("N", 2)]))
    for kt, c, t in [(7, 8, 15), (7, 64, 150), (3, 4, 1)]:
        name = "temporal_attention_k%d_C%d_T%d" % (kt, c, t)
        one_input_layer(w, name, lambda: TemporalAttention(kt), (2, c, t),
                        OrderedDict([("layer", "temporal_attention"), ("kernel", kt), ("channels", c), ("T", t),
                                     ("N", 2)]))


def lstm_fixtures(w):
    def fn(m, x, h0, c0):
        hs, (h, c) = m(x, (h0[None], c0[None]))
        return OrderedDict([("h_seq", hs), ("h_n", h[0]), ("c_n", c[0])])

    for c, h, l in [(8, 16, 5), (68, 64, 3)]:
        name = "lstm_%d_%d_L%d" % (c, h, l)
        seed(name)
        m = randomize(nn.LSTM(c, h, batch_first=True))
        inputs = OrderedDict([("x", torch.randn(2, l, c)), ("h0", torch.randn(2, h) * 0.5),
                              ("c0", torch.randn(2, h) * 0.5)])
        w.layer(name, m, fn, inputs,
                OrderedDict([("layer", "lstm"), ("input_size", c), ("hidden_size", h), ("L", l), ("N", 2),
                             ("gates", "ifgo")]))


# ---------------------------------------------------------------- networks

def make_adf(name, fusion, attention, cs=8, hidden=16):
    seed(name)
    cfg = dict(SMALL, emg_channels=cs, classes=CLASSES, attention=attention, reduction=4,
               hidden=hidden, fusion=fusion)
    m = randomize(AdfNet(cfg))
    with torch.no_grad():
        lo, hi = emg_bounds(cs)
        m.norm.emg_min.copy_(lo)
        m.norm.emg_max.copy_(hi)
        if fusion == "dual":
            m.fusion_weight.copy_(uniform((2,), 0.3, 1.2))
    return m


def adf_fn(m, emg, quat):
    return {"logits": m(emg, quat)}


def adf_inputs(m, n, t):
    lo, hi = m.norm.emg_min.clone(), m.norm.emg_max.clone()
    cs = m.config["emg_channels"]
    return OrderedDict([("emg", raw_emg(lo, hi, (n, cs, t))),
                        ("quat", random_quaternions((n, t)))])


def adf_fixtures(w):
    for fusion in ["dual", "data", "feature", "emg_only"]:
        for att in [True, False]:
            name = "adf_%s_%s" % (fusion, "att" if att else "noatt")
            m = make_adf(name, fusion, att)
            inputs = adf_inputs(m, 3, 15)
            check_canonical(m, inputs)
            w.network(name, "adf", m, adf_fn, inputs,
                      OrderedDict([("network", "adf"), ("prefix", "adf"), ("fusion", fusion),
                                   ("attention", att), ("N", 3), ("T", 15)]), SMALL_WINDOW)
    name = "adf_dual_att_64ch_T150"
    m = make_adf(name, "dual", True, cs=64, hidden=128)
    inputs = adf_inputs(m, 1, 150)
    w.network(name, "adf", m, adf_fn, inputs,
              OrderedDict([("network", "adf"), ("prefix", "adf"), ("fusion", "dual"),
                           ("attention", True), ("N", 1), ("T", 150)]), FULL_WINDOW)


def check_canonical(m, inputs):
    """Flipping every quaternion's sign leaves the output unchanged."""
    with torch.no_grad():
        a = m.double()(inputs["emg"].double(), inputs["quat"].double())
        b = m(inputs["emg"].double(), -inputs["quat"].double())
        m.float()
    assert torch.equal(a, b)


def make_mcf(name, fusion, attention, gesture="CG"):
    seed(name)
    cfg = dict(SMALL, gesture=gesture, attention=attention, temporal_kernel=7, lstm_hidden=16, fusion=fusion)
    m = randomize(McfNet(cfg))
    with torch.no_grad():
        lo, hi = emg_bounds(cfg["emg_channels"])
        m.norm.emg_min.copy_(lo)
        m.norm.emg_max.copy_(hi)
        m.norm.force_scale.fill_(20.0 + float(torch.randn(())))
        m.norm.force_offset.fill_(5.0 + 0.5 * float(torch.randn(())))
    return m


def mcf_fn(m, emg, quat, h0, c0):
    force, (h, c) = m(emg, quat, (h0, c0))
    force0, _ = m(emg, quat)
    return OrderedDict([("force", force), ("h_n", h), ("c_n", c), ("force_zero_state", force0)])


def mcf_fixtures(w):
    n, l, t = 3, 4, 15
    for fusion in ["dual", "emg_only"]:
        for att in [True, False]:
            name = "mcf_%s_%s" % (fusion, "att" if att else "noatt")
            m = make_mcf(name, fusion, att)
            hsz = m.config["lstm_hidden"]
            lo, hi = m.norm.emg_min.clone(), m.norm.emg_max.clone()
            inputs = OrderedDict([
                ("emg", raw_emg(lo, hi, (n, l, m.config["emg_channels"], t))),
                ("quat", random_quaternions((n, l, t))),
                ("h0", torch.randn(n, hsz) * 0.5),
                ("c0", torch.randn(n, hsz) * 0.5),
            ])
            w.network(name, "mcf.CG", m, mcf_fn, inputs,
                      OrderedDict([("network", "mcf"), ("prefix", "mcf.CG"), ("fusion", fusion),
                                   ("attention", att), ("N", n), ("L", l), ("T", t)]), SMALL_WINDOW)


def make_zupt(name):
    seed(name)
    m = randomize(StationarityMlp())
    with torch.no_grad():
        m.norm.mean.copy_(torch.randn(36) * 2.0)
        m.norm.std.copy_(uniform((36,), 0.3, 3.0))
    return m


def zupt_fixtures(w):
    name = "zupt_mlp"
    m = make_zupt(name)
    imu = m.norm.mean + m.norm.std * torch.randn(5, 36) * 1.5
    w.network(name, "zupt", m, lambda m, imu: {"logits": m(imu)}, OrderedDict([("imu", imu)]),
              OrderedDict([("network", "zupt"), ("prefix", "zupt"), ("N", 5)]), SMALL_WINDOW)


def model_small(w):
    name = "model_small"
    nets = OrderedDict([
        ("adf", make_adf(name + ".adf", "dual", True)),
        ("mcf.CG", make_mcf(name + ".mcf.CG", "dual", True, "CG")),
        ("mcf.SG", make_mcf(name + ".mcf.SG", "dual", True, "SG")),
        ("zupt", make_zupt(name + ".zupt")),
    ])
    path = w.path(name)
    save_model(path, nets, {}, SMALL_WINDOW, CALIBRATION, WRIST)
    modules, meta, extra = load_model_file(path)
    assert list(modules) == list(nets) and not extra
    for p, m in nets.items():
        a, b = m.state_dict(), modules[p].state_dict()
        assert list(a) == list(b) and all(torch.equal(a[k], b[k]) for k in a), p
    w.files.append(name)
    print("%-40s %9d B  (model file, no inputs)" % (name, os.path.getsize(path)))


def write_fixtures(doc, makers, writer=None):
    """The command line of the fixture scripts: --out, torch single-threaded
    and deterministic, each maker writing through one writer (a Writer
    unless given its class), and a total."""
    ap = argparse.ArgumentParser(description=doc.splitlines()[0])
    ap.add_argument("--out", default=os.path.join(HERE, "..", "tests", "fixtures"))
    args = ap.parse_args()
    torch.set_num_threads(1)
    torch.use_deterministic_algorithms(True)
    out = os.path.normpath(args.out)
    os.makedirs(out, exist_ok=True)
    w = (writer or Writer)(out)
    for make in makers:
        make(w)
    total = sum(os.path.getsize(w.path(f)) for f in w.files)
    print("%d files, %d bytes in %s" % (len(w.files), total, out))
    return w


def main():
    w = write_fixtures(__doc__, [conv1d_fixtures, batchnorm_fixtures, linear_fixtures, block_fixtures, lstm_fixtures,
                                 adf_fixtures, mcf_fixtures, zupt_fixtures, model_small])
    # train_*.safetensors are written by make_train_fixtures.py
    stale = sorted(f for f in os.listdir(w.out)
                   if f.endswith(".safetensors") and not f.startswith("train_")
                   and f[:-len(".safetensors")] not in w.files)
    if stale:
        print("warning: files not written by this script: %s" % ", ".join(stale))


if __name__ == "__main__":
    main()
