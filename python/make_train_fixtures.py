#!/usr/bin/python3
"""Write the PyTorch training fixtures tests/fixtures/train_*.safetensors.

    /usr/bin/python3 python/make_train_fixtures.py [--out DIR]

Each fixture is a midhmi model file (one network, its initial parameters F32,
``num_batches_tracked`` I64) with extra tensors describing ONE training step
on one batch:

  input.*            the batch (F32; targets I64) and, for ADF-Net, the class
                     weights;
  expected.loss      F64 [], the loss of the training forward in float64 (the
                     F32 parameters and inputs cast to double);
  expected.f32.loss  F32 [], the same loss from a float32 run;
  expected.logits / expected.force
                     F64, the network output of that training forward;
  grad.<p>           F64, d loss / d parameter, for every parameter <p>
                     (full name with the network prefix);
  running.<b>        the BatchNorm running_mean / running_var (F64) and
                     num_batches_tracked (I64) after the training forward;
  adam.<p>           F64, the parameters after one torch.optim.Adam step;
  adamw.<p>          F64, the parameters after one torch.optim.AdamW step;
  clip.<p>           F64, grad.<p> after clip_grad_norm_(max_norm=0.5);
  expected.grad_norm F64 [], the total 2-norm of grad.* before clipping.

Both optimisers start from the initial parameters (cast to double) and the
unclipped grad.*. The modules are in training mode (BatchNorm normalises with
the batch statistics and updates its running statistics), with no dropout.
``__metadata__["fixture"]`` describes the loss, the optimisers, the clipping
and the shapes; ``__metadata__["midhmi"]`` is the model-file metadata.

Each fixture draws from its own seed (the CRC-32 of its name), with one torch
thread, so the files are byte-identical from run to run.
"""

import copy
import os
import sys
from collections import OrderedDict

import numpy as np
import torch
from torch import nn
import torch.nn.functional as F

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)

from make_fixtures import (CALIBRATION, SMALL_WINDOW, WRIST, FixtureDir, dumps, f32, f64,  # noqa: E402
                           make_adf, make_mcf, make_zupt, random_quaternions, raw_emg, uniform, write_fixtures)
from midhmi.torch.model_file import load_model_file, save_model  # noqa: E402

LR = 1e-3
BETAS = (0.9, 0.999)
EPS = 1e-8
WEIGHT_DECAY = 0.01
MAX_NORM = 0.5
CLIP_EPS = 1e-6          # torch.nn.utils.clip_grad_norm_: max_norm / (total_norm + 1e-6)

ADF_N, ADF_T = 6, 15
MCF_S, MCF_L, MCF_T = 3, 4, 15
ZUPT_N = 16

# ---------------------------------------------------------------- descriptions

ADF_LOSS = OrderedDict([
    ("name", "weighted_cross_entropy"),
    ("definition", "loss = sum_i w[y_i] * (logsumexp(logits_i) - logits_i[y_i]) / sum_i w[y_i], "
                   "w = input.class_weight, y = input.target, i over the N windows of the batch "
                   "(torch.nn.functional.cross_entropy(logits, target, weight=w), reduction mean)"),
    ("pytorch", "torch.nn.functional.cross_entropy(logits, target, weight=class_weight, reduction='mean')"),
])

MCF_LOSS = OrderedDict([
    ("name", "normalised_force_mse"),
    ("definition", "loss = mean over all S*L windows of ((force_pred - force_target) / norm.force_scale)^2, "
                   "force_pred = out(h) * norm.force_scale + norm.force_offset in newtons, "
                   "force_target = input.force in newtons; the LSTM starts every sequence from a zero state"),
    ("pytorch", "(((force_pred - force_target) / norm.force_scale) ** 2).mean()"),
])

ZUPT_LOSS = OrderedDict([
    ("name", "cross_entropy"),
    ("definition", "loss = mean_i (logsumexp(logits_i) - logits_i[y_i]), y = input.target in {0, 1} "
                   "(1 = stationary), i over the N samples, no class weights"),
    ("pytorch", "torch.nn.functional.cross_entropy(logits, target, reduction='mean')"),
])


def batchnorm_note(batch, n):
    return OrderedDict([
        ("mode", "train"),
        ("batch", batch),
        ("statistics", "per channel over every window of the batch and every time step "
                       "(n = %s values per channel): mean and biased variance (divisor n) normalise, "
                       "y = (x - mean) / sqrt(var + 1e-5) * weight + bias" % n),
        ("running_update", "running = (1 - 0.1) * running + 0.1 * batch statistic; running_var uses the "
                           "unbiased variance (divisor n - 1); num_batches_tracked += 1"),
        ("note", "the conv1/conv2 biases of every ResBlock feed a BatchNorm, so their exact gradient "
                 "is zero; grad.* holds float64 rounding noise there (|g| < 1e-15) and Adam moves "
                 "them by less than 1e-10 (lr * |g| / (|g| + eps)); in a float32 run the noise is up to "
                 "about 5e-8 (PyTorch float32 on these files) and one Adam step moves them by up to "
                 "about lr, so compare adam.*/adamw.* of these biases with an absolute tolerance of lr, "
                 "or feed the stored grad.* to the optimiser"),
    ])


def optimiser_note():
    return OrderedDict([
        ("start", "the initial parameters (F32 cast to float64) and the unclipped grad.*; "
                  "every parameter (module.parameters(), i.e. every state tensor but the buffers "
                  "norm.*, running_mean, running_var, num_batches_tracked) in one parameter group"),
        ("adam", OrderedDict([
            ("torch", "torch.optim.Adam"), ("lr", LR), ("betas", list(BETAS)), ("eps", EPS),
            ("weight_decay", 0.0), ("amsgrad", False), ("steps", 1),
            ("update", "m = (1 - b1) g; v = (1 - b2) g^2; "
                       "p -= (lr / (1 - b1)) * m / (sqrt(v) / sqrt(1 - b2) + eps)"),
        ])),
        ("adamw", OrderedDict([
            ("torch", "torch.optim.AdamW"), ("lr", LR), ("betas", list(BETAS)), ("eps", EPS),
            ("weight_decay", WEIGHT_DECAY), ("amsgrad", False), ("steps", 1),
            ("update", "p *= 1 - lr * weight_decay (every parameter, biases included), then the Adam update"),
        ])),
        ("clip", OrderedDict([
            ("torch", "torch.nn.utils.clip_grad_norm_"), ("max_norm", MAX_NORM), ("norm_type", 2),
            ("update", "total = sqrt(sum of grad^2 over every parameter); "
                       "coef = min(1, max_norm / (total + 1e-6)); clip = grad * coef"),
        ])),
    ])


# ---------------------------------------------------------------- the step

def bn_buffers(module):
    """Full names (without the network prefix) of the BatchNorm buffers."""
    names = []
    for mname, m in module.named_modules():
        if isinstance(m, nn.BatchNorm1d):
            for b in ("running_mean", "running_var", "num_batches_tracked"):
                names.append(mname + "." + b)
    return names


def to_double(inputs):
    return OrderedDict((k, v.double() if v.is_floating_point() else v) for k, v in inputs.items())


def train_step(module, loss_fn, inputs):
    """One training step of ``module`` (float32, its initial state) on ``inputs``.

    ``loss_fn(module, **inputs) -> (loss, output)``. Returns a dict of float64
    results (and the float32 loss)."""
    # float32 run (its own copy: the forward updates the running statistics)
    m32 = copy.deepcopy(module).train()
    with torch.no_grad():
        loss32, _ = loss_fn(m32, **inputs)

    # float64 run with gradients
    m64 = copy.deepcopy(module).double().train()
    m64.zero_grad(set_to_none=True)
    loss64, out64 = loss_fn(m64, **to_double(inputs))
    loss64.backward()
    grads = OrderedDict()
    for name, p in m64.named_parameters():
        assert p.grad is not None, "parameter %s gets no gradient" % name
        grads[name] = p.grad.detach().clone()
    state = m64.state_dict()
    running = OrderedDict((b, state[b].detach().clone()) for b in bn_buffers(m64))

    def stepped(opt_cls, **kw):
        m = copy.deepcopy(module).double()
        for name, p in m.named_parameters():
            p.grad = grads[name].clone()
        opt = opt_cls(m.parameters(), **kw)
        opt.step()
        return OrderedDict((name, p.detach().clone()) for name, p in m.named_parameters())

    adam = stepped(torch.optim.Adam, lr=LR, betas=BETAS, eps=EPS, weight_decay=0.0)
    adamw = stepped(torch.optim.AdamW, lr=LR, betas=BETAS, eps=EPS, weight_decay=WEIGHT_DECAY)

    mc = copy.deepcopy(module).double()
    for name, p in mc.named_parameters():
        p.grad = grads[name].clone()
    total = torch.nn.utils.clip_grad_norm_(mc.parameters(), max_norm=MAX_NORM, norm_type=2.0)
    clip = OrderedDict((name, p.grad.detach().clone()) for name, p in mc.named_parameters())

    return OrderedDict([("loss32", loss32.detach()), ("loss64", loss64.detach()), ("output", out64.detach()),
                        ("grads", grads), ("running", running), ("adam", adam), ("adamw", adamw),
                        ("clip", clip), ("grad_norm", total.detach())])


def step_tensors(prefix, inputs, output_name, r):
    t = OrderedDict()
    for k, v in inputs.items():
        t["input." + k] = f32(v) if v.is_floating_point() else v.to(torch.int64).numpy()
    t["expected.loss"] = f64(r["loss64"])
    t["expected.f32.loss"] = f32(r["loss32"])
    t["expected." + output_name] = f64(r["output"])
    t["expected.grad_norm"] = f64(r["grad_norm"])
    for group, key in (("grad", "grads"), ("running", "running"), ("adam", "adam"),
                       ("adamw", "adamw"), ("clip", "clip")):
        for name, v in r[key].items():
            full = "%s.%s.%s" % (group, prefix, name)
            t[full] = f64(v) if v.is_floating_point() else v.to(torch.int64).numpy()
    return t


def shapes(tensors):
    out = OrderedDict()
    for k, v in tensors.items():
        if k.startswith("input.") or k.startswith("expected."):
            out[k] = [int(d) for d in v.shape]
    return out


class Writer(FixtureDir):
    def write(self, name, prefix, module, loss_fn, inputs, output_name, info):
        r = train_step(module, loss_fn, inputs)
        extra = step_tensors(prefix, inputs, output_name, r)
        info = OrderedDict(info)
        info["shapes"] = shapes(extra)
        info["tensor_groups"] = OrderedDict([
            ("<prefix>.<name>", "initial parameters and buffers (F32; num_batches_tracked I64)"),
            ("expected.loss", "F64 [] loss of the training forward, float64 run"),
            ("expected.f32.loss", "F32 [] the same loss, float32 run"),
            ("expected." + output_name, "F64 network output of the training forward"),
            ("grad.<prefix>.<param>", "F64 gradient of expected.loss"),
            ("running.<prefix>.<bn>.{running_mean,running_var,num_batches_tracked}",
             "BatchNorm state after the training forward (F64; I64)"),
            ("adam.<prefix>.<param>", "F64 parameters after one Adam step"),
            ("adamw.<prefix>.<param>", "F64 parameters after one AdamW step"),
            ("clip.<prefix>.<param>", "F64 grad.* after clip_grad_norm_"),
            ("expected.grad_norm", "F64 [] total 2-norm of grad.* before clipping"),
        ])
        info.update(optimiser_note())
        info["float64"] = ("every F64 value comes from the F32 parameters and inputs cast to float64 "
                           "and evaluated in float64")
        save_model(self.path(name), {prefix: module}, {}, SMALL_WINDOW, CALIBRATION, WRIST,
                   extra_tensors=extra, extra_metadata=OrderedDict([("fixture", dumps(info))]))
        self._check(name, prefix, loss_fn, extra)
        self.files.append(name)
        g = np.concatenate([v.ravel() for k, v in extra.items() if k.startswith("grad.")])
        coef = min(1.0, MAX_NORM / (float(r["grad_norm"]) + CLIP_EPS))
        print("%-32s %8d B  loss %10.6f  |f32-f64| %8.2g  grad_norm %8.4f  clip coef %6.4f  "
              "min|grad| %8.2g  zero grads %d"
              % (name, os.path.getsize(self.path(name)), float(r["loss64"]),
                 abs(float(r["loss32"]) - float(r["loss64"])), float(r["grad_norm"]), coef,
                 float(np.abs(g[g != 0]).min()), int((g == 0).sum())))

    def _check(self, name, prefix, loss_fn, extra):
        """The file reloads as a model file, its extra tensors read back
        unchanged and its float32 training loss is reproduced bit for bit."""
        modules, _, got = load_model_file(self.path(name), allow_extra=True)
        ins = OrderedDict((k[len("input."):], torch.from_numpy(v)) for k, v in got.items()
                          if k.startswith("input."))
        m = modules[prefix].train()
        with torch.no_grad():
            loss32, _ = loss_fn(m, **ins)
        assert np.array_equal(f32(loss32), got["expected.f32.loss"]), name
        for k, v in extra.items():
            assert got[k].dtype == v.dtype and np.array_equal(got[k], v), (name, k)


# ---------------------------------------------------------------- networks

def adf_loss(m, emg, quat, target, class_weight):
    logits = m(emg, quat)
    return F.cross_entropy(logits, target, weight=class_weight, reduction="mean"), logits


def adf_train_fixtures(w):
    for fusion, att in (("dual", True), ("emg_only", False)):
        name = "train_adf_%s_%s" % (fusion, "att" if att else "noatt")
        m = make_adf(name, fusion, att)              # seeds with the name; dropout 0
        lo, hi = m.norm.emg_min.clone(), m.norm.emg_max.clone()
        cs = m.config["emg_channels"]
        n_classes = len(m.classes)
        inputs = OrderedDict([
            ("emg", raw_emg(lo, hi, (ADF_N, cs, ADF_T))),
            ("quat", random_quaternions((ADF_N, ADF_T))),
            ("target", torch.randint(0, n_classes, (ADF_N,), dtype=torch.int64)),
            ("class_weight", uniform((n_classes,), 0.3, 2.0)),
        ])
        assert bool((inputs["quat"][:, 0, :] < 0).any())
        info = OrderedDict([
            ("network", "adf"), ("prefix", "adf"), ("type", "adfnet"), ("fusion", fusion), ("attention", att),
            ("N", ADF_N), ("T", ADF_T), ("dropout", 0.0),
            ("inputs", "input.emg raw sEMG [N, Cs, T] (normalised by the network with norm.emg_min/max), "
                       "input.quat [N, 4, T] (some w < 0; made canonical by the network%s), "
                       "input.target I64 [N] class indices, input.class_weight [n_classes]"
                       % ("; unused by emg_only" if fusion == "emg_only" else "")),
            ("loss", ADF_LOSS),
            ("batchnorm", batchnorm_note("the N windows of the batch", "N*T = %d" % (ADF_N * ADF_T))),
        ])
        w.write(name, "adf", m, adf_loss, inputs, "logits", info)


def mcf_loss(m, emg, quat, force):
    pred, _ = m(emg, quat)                           # zero initial LSTM state
    return (((pred - force) / m.norm.force_scale) ** 2).mean(), pred


def check_mcf_batches_windows(m, inputs):
    """Every BatchNorm of the feature extractors sees all S*L windows as one
    batch in the training forward."""
    seen = []
    hooks = [mod.register_forward_hook(lambda mod, args, out: seen.append(tuple(args[0].shape)))
             for mod in m.modules() if isinstance(mod, nn.BatchNorm1d)]
    try:
        with torch.no_grad():
            mcf_loss(copy.deepcopy(m).train(), **inputs)
    finally:
        for h in hooks:
            h.remove()
    s, l, _, t = inputs["emg"].shape
    assert seen and all(sh[0] == s * l and sh[2] == t for sh in seen), seen


def mcf_train_fixtures(w):
    for fusion, att in (("dual", True), ("emg_only", False)):
        name = "train_mcf_%s_%s" % (fusion, "att" if att else "noatt")
        m = make_mcf(name, fusion, att)              # force_scale ~ 20, force_offset ~ 5
        lo, hi = m.norm.emg_min.clone(), m.norm.emg_max.clone()
        cs = m.config["emg_channels"]
        inputs = OrderedDict([
            ("emg", raw_emg(lo, hi, (MCF_S, MCF_L, cs, MCF_T))),
            ("quat", random_quaternions((MCF_S, MCF_L, MCF_T))),
            ("force", uniform((MCF_S, MCF_L), 0.0, 30.0)),
        ])
        assert bool((inputs["quat"][:, :, 0, :] < 0).any())
        check_mcf_batches_windows(m, inputs)
        info = OrderedDict([
            ("network", "mcf"), ("prefix", "mcf.CG"), ("type", "mcfnet"), ("fusion", fusion), ("attention", att),
            ("S", MCF_S), ("L", MCF_L), ("T", MCF_T),
            ("inputs", "input.emg raw sEMG [S, L, Cs, T], input.quat [S, L, 4, T] (some w < 0%s), "
                       "input.force [S, L] target force in newtons; S sequences of L consecutive windows, "
                       "zero initial LSTM state (h0 = c0 = 0) for every sequence"
                       % ("; unused by emg_only" if fusion == "emg_only" else "")),
            ("loss", MCF_LOSS),
            ("batchnorm", batchnorm_note(
                "all S*L windows of the batch at once: [S, L, C, T] is reshaped to [S*L, C, T] before "
                "the feature extractors, so one BatchNorm call sees S*L windows",
                "S*L*T = %d" % (MCF_S * MCF_L * MCF_T))),
        ])
        w.write(name, "mcf.CG", m, mcf_loss, inputs, "force", info)


def zupt_loss(m, imu, target):
    logits = m(imu)
    return F.cross_entropy(logits, target, reduction="mean"), logits


def zupt_train_fixtures(w):
    name = "train_zupt_mlp"
    m = make_zupt(name)
    imu = m.norm.mean + m.norm.std * torch.randn(ZUPT_N, 36) * 1.5
    target = torch.randint(0, 2, (ZUPT_N,), dtype=torch.int64)
    assert 0 < int(target.sum()) < ZUPT_N
    inputs = OrderedDict([("imu", imu), ("target", target)])
    info = OrderedDict([
        ("network", "zupt"), ("prefix", "zupt"), ("type", "stationarity_mlp"), ("N", ZUPT_N),
        ("inputs", "input.imu [N, 36] (standardised by the network with norm.mean/std), "
                   "input.target I64 [N] in {0, 1} (1 = stationary)"),
        ("loss", ZUPT_LOSS),
        ("batchnorm", "none"),
    ])
    w.write(name, "zupt", m, zupt_loss, inputs, "logits", info)


def main():
    write_fixtures(__doc__, [adf_train_fixtures, mcf_train_fixtures, zupt_train_fixtures], Writer)


if __name__ == "__main__":
    main()
