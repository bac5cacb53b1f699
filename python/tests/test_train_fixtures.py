"""The training fixtures tests/fixtures/train_*.safetensors, recomputed.

    /usr/bin/python3 -m unittest discover python/tests

Each fixture's loss, gradients and BatchNorm running statistics are
recomputed in float64 from the file's own parameters and inputs, and the
stored optimiser results are checked against the update formulas written
out by hand (not torch.optim), as a C++ trainer implements them.
"""

import json
import os
import sys
import unittest

import numpy as np
import torch
import torch.nn.functional as F

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))

from midhmi.torch.model_file import load_model_file  # noqa: E402
from midhmi.torch.safetensors_io import read_safetensors  # noqa: E402

torch.set_num_threads(1)

FIXTURES = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "tests", "fixtures")
FILES = [
    ("train_adf_dual_att", "adf"),
    ("train_adf_emg_only_noatt", "adf"),
    ("train_mcf_dual_att", "mcf.CG"),
    ("train_mcf_emg_only_noatt", "mcf.CG"),
    ("train_zupt_mlp", "zupt"),
]


def path(name):
    return os.path.join(FIXTURES, name + ".safetensors")


def load(name):
    """(modules, extra, tensors, fixture metadata) of a fixture."""
    modules, _, extra = load_model_file(path(name), allow_extra=True)
    tensors, md = read_safetensors(path(name))
    return modules, extra, tensors, json.loads(md["fixture"])


def inputs_of(extra, double=True):
    out = {}
    for k, v in extra.items():
        if k.startswith("input."):
            t = torch.from_numpy(v.copy())
            out[k[len("input."):]] = t.double() if (double and t.is_floating_point()) else t
    return out


def manual_loss(prefix, m, ins):
    """The loss as the fixtures define it, written out."""
    if prefix == "adf":
        logits = m(ins["emg"], ins["quat"])
        nll = torch.logsumexp(logits, dim=1) - logits.gather(1, ins["target"][:, None])[:, 0]
        w = ins["class_weight"][ins["target"]]
        return (w * nll).sum() / w.sum()
    if prefix == "zupt":
        logits = m(ins["imu"])
        nll = torch.logsumexp(logits, dim=1) - logits.gather(1, ins["target"][:, None])[:, 0]
        return nll.mean()
    force, _ = m(ins["emg"], ins["quat"])
    return (((force - ins["force"]) / m.norm.force_scale) ** 2).mean()


def close(test, got, want, what, rtol=1e-10):
    got = np.asarray(got, dtype=np.float64)
    want = np.asarray(want, dtype=np.float64)
    scale = max(1e-300, float(np.abs(want).max()) if want.size else 1.0)
    err = float(np.abs(got - want).max()) if want.size else 0.0
    test.assertLessEqual(err, rtol * scale + 1e-15, "%s: max error %.3g (scale %.3g)" % (what, err, scale))


class TrainFixtures(unittest.TestCase):
    def test_loss_gradients_running_stats(self):
        for name, prefix in FILES:
            with self.subTest(fixture=name):
                modules, extra, tensors, _ = load(name)
                m = modules[prefix].double().train()
                ins = inputs_of(extra)
                loss = manual_loss(prefix, m, ins)
                loss.backward()
                close(self, loss.item(), extra["expected.loss"], "loss")
                names = [n for n, _ in m.named_parameters()]
                self.assertEqual(sorted("grad.%s.%s" % (prefix, n) for n in names),
                                 sorted(k for k in extra if k.startswith("grad.")))
                for n, p in m.named_parameters():
                    close(self, p.grad.numpy(), extra["grad.%s.%s" % (prefix, n)], "grad " + n)
                state = m.state_dict()
                running = [k for k in extra if k.startswith("running.")]
                self.assertEqual(len(running) == 0, prefix == "zupt")
                for k in running:
                    n = k[len("running.%s." % prefix):]
                    if n.endswith("num_batches_tracked"):
                        self.assertEqual(extra[k].dtype, np.int64)
                        self.assertEqual(int(extra[k]), int(state[n]))
                        self.assertEqual(int(extra[k]), int(tensors["%s.%s" % (prefix, n)]) + 1)
                    else:
                        close(self, state[n].numpy(), extra[k], k)

    def test_float32_loss(self):
        for name, prefix in FILES:
            with self.subTest(fixture=name):
                modules, extra, _, _ = load(name)
                m = modules[prefix].train()
                with torch.no_grad():
                    loss = manual_loss(prefix, m, inputs_of(extra, double=False))
                self.assertEqual(extra["expected.f32.loss"].dtype, np.float32)
                close(self, loss.item(), extra["expected.f32.loss"], "f32 loss", rtol=1e-6)
                close(self, extra["expected.f32.loss"], extra["expected.loss"], "f32 vs f64", rtol=1e-5)

    def test_mcf_batchnorm_sees_all_windows(self):
        """In McfNet training every BatchNorm normalises one batch of S*L
        windows: its running statistics move by 0.1 towards the mean and the
        unbiased variance over (S*L windows, T)."""
        modules, extra, _, _ = load("train_mcf_dual_att")
        m = modules["mcf.CG"].double().train()
        ins = inputs_of(extra)
        s, l, _, t = ins["emg"].shape
        bn = m.fe_emg.blocks[0].bn1
        rm0, rv0 = bn.running_mean.clone(), bn.running_var.clone()
        seen = []
        h = bn.register_forward_hook(lambda mod, args, out: seen.append(args[0].detach().clone()))
        with torch.no_grad():
            manual_loss("mcf.CG", m, ins)
        h.remove()
        self.assertEqual(len(seen), 1)
        x = seen[0]
        self.assertEqual(tuple(x.shape), (s * l, 8, t))
        mean = x.mean(dim=(0, 2))
        var = x.var(dim=(0, 2), unbiased=True)
        close(self, (0.9 * rm0 + 0.1 * mean).numpy(),
              extra["running.mcf.CG.fe_emg.blocks.0.bn1.running_mean"], "running_mean")
        close(self, (0.9 * rv0 + 0.1 * var).numpy(),
              extra["running.mcf.CG.fe_emg.blocks.0.bn1.running_var"], "running_var")

    def test_optimiser_formulas(self):
        for name, prefix in FILES:
            with self.subTest(fixture=name):
                _, extra, tensors, info = load(name)
                lr, (b1, b2), eps = info["adam"]["lr"], info["adam"]["betas"], info["adam"]["eps"]
                wd = info["adamw"]["weight_decay"]
                max_norm = info["clip"]["max_norm"]
                grads = {k[len("grad."):]: v for k, v in extra.items() if k.startswith("grad.")}
                total = np.sqrt(sum(float((g * g).sum()) for g in grads.values()))
                close(self, total, extra["expected.grad_norm"], "grad_norm", rtol=1e-12)
                coef = min(1.0, max_norm / (total + 1e-6))
                self.assertLess(coef, 1.0)
                for p, g in grads.items():
                    p0 = tensors[p].astype(np.float64)
                    m1 = (1 - b1) * g
                    v1 = (1 - b2) * g * g
                    step = (lr / (1 - b1)) * m1 / (np.sqrt(v1) / np.sqrt(1 - b2) + eps)
                    close(self, p0 - step, extra["adam." + p], "adam " + p, rtol=1e-14)
                    close(self, p0 * (1 - lr * wd) - step, extra["adamw." + p], "adamw " + p, rtol=1e-14)
                    close(self, g * coef, extra["clip." + p], "clip " + p, rtol=1e-14)


if __name__ == "__main__":
    unittest.main()
