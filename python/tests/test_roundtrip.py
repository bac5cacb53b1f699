"""Round trips of the safetensors I/O and the midhmi model file.

    /usr/bin/python3 -m unittest discover python/tests
"""

import json
import os
import struct
import sys
import tempfile
import unittest
from collections import OrderedDict

import numpy as np
import torch

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))

from midhmi.torch import AdfNet, McfNet, StationarityMlp  # noqa: E402
from midhmi.torch.blocks import canonical_quaternions  # noqa: E402
from midhmi.torch.model_file import ModelFileError, load_model, load_model_file, save_model  # noqa: E402
from midhmi.torch.safetensors_io import SafetensorsError, read_safetensors, write_safetensors  # noqa: E402

torch.set_num_threads(1)

CLASSES = ["Re", "CG", "SG", "LG", "HG", "PP", "TP", "LP"]
WINDOW = {"rate_hz": 2000, "length": 15, "step": 8}
CALIBRATION = {"q_offset": [1, 0, 0, 0]}
FIXTURES = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "tests", "fixtures")


def perturb(module):
    with torch.no_grad():
        for m in module.modules():
            if isinstance(m, torch.nn.BatchNorm1d):
                m.running_mean.normal_(0, 0.5)
                m.running_var.uniform_(0.5, 2.0)
                m.weight.uniform_(0.5, 1.5)
                m.bias.normal_(0, 0.3)
                m.num_batches_tracked.fill_(17)
        for name, b in module.named_buffers():
            if name.endswith("emg_min"):
                b.uniform_(-50, 0)
            elif name.endswith("emg_max"):
                b.uniform_(60, 120)
            elif name.endswith("std") or name.endswith("force_scale"):
                b.uniform_(0.5, 3.0)
            elif name.endswith("mean") and name.startswith("norm") or name.endswith("force_offset"):
                b.normal_(0, 1)
        if hasattr(module, "fusion_weight"):
            module.fusion_weight.copy_(torch.tensor([0.8, 0.3]))
    return module.eval()


def unit_quats(*shape_nt):
    q = torch.randn(shape_nt + (4,))
    q = q / q.norm(dim=-1, keepdim=True)
    return q.movedim(-1, -2).contiguous()


class TmpDir(unittest.TestCase):
    def setUp(self):
        self._tmp = tempfile.TemporaryDirectory()
        self.dir = self._tmp.name
        torch.manual_seed(1234)

    def tearDown(self):
        self._tmp.cleanup()

    def path(self, name):
        return os.path.join(self.dir, name)


class SafetensorsRoundTrip(TmpDir):
    def test_dtypes_shapes_metadata(self):
        rng = np.random.default_rng(5)
        tensors = OrderedDict([
            ("a.f32", rng.standard_normal((2, 3, 4)).astype(np.float32)),
            ("b.f64", rng.standard_normal((5,))),
            ("c.i64", np.array([1, -2, 3], dtype=np.int64)),
            ("d.scalar", np.array(2.5, dtype=np.float32)),
            ("e.empty", np.zeros((0, 3), dtype=np.float32)),
            ("f.u8", np.arange(7, dtype=np.uint8)),
            ("g.torch", torch.arange(6, dtype=torch.float32).reshape(2, 3)),
        ])
        md = {"k": "v", "json": json.dumps({"x": [1, 2]})}
        p = self.path("t.safetensors")
        n = write_safetensors(p, tensors, md)
        self.assertEqual(n, os.path.getsize(p))
        back, md2 = read_safetensors(p)
        self.assertEqual(list(back), list(tensors))
        self.assertEqual(dict(md2), md)
        for k, v in tensors.items():
            v = v.numpy() if isinstance(v, torch.Tensor) else v
            self.assertEqual(back[k].dtype, v.dtype, k)
            self.assertEqual(back[k].shape, v.shape, k)
            np.testing.assert_array_equal(back[k], v)

    def test_layout(self):
        p = self.path("t.safetensors")
        write_safetensors(p, OrderedDict([("x", np.ones(3, np.float32)), ("y", np.zeros(2, np.int64))]))
        with open(p, "rb") as f:
            blob = f.read()
        (n,) = struct.unpack("<Q", blob[:8])
        self.assertEqual(n % 8, 0)
        header = json.loads(blob[8:8 + n])
        self.assertNotIn("__metadata__", header)
        self.assertEqual(header["x"], {"dtype": "F32", "shape": [3], "data_offsets": [0, 12]})
        self.assertEqual(header["y"], {"dtype": "I64", "shape": [2], "data_offsets": [12, 28]})
        self.assertEqual(len(blob), 8 + n + 28)
        self.assertEqual(blob[8 + n:8 + n + 4], struct.pack("<f", 1.0))

    def test_rejects_bad_files(self):
        p = self.path("t.safetensors")
        write_safetensors(p, OrderedDict([("x", np.ones(4, np.float32))]))
        with open(p, "rb") as f:
            good = f.read()
        (n,) = struct.unpack("<Q", good[:8])

        def bad(blob):
            with open(p, "wb") as f:
                f.write(blob)
            with self.assertRaises(SafetensorsError):
                read_safetensors(p)

        bad(good[:5])                                       # no header length
        bad(struct.pack("<Q", 1 << 40) + good[8:])          # header length past the end
        bad(good[:-4])                                      # truncated data
        bad(good + b"\0" * 4)                               # trailing bytes
        header = json.loads(good[8:8 + n])
        header["x"]["data_offsets"] = [0, 32]
        text = json.dumps(header).encode()
        text += b" " * (-len(text) % 8)
        bad(struct.pack("<Q", len(text)) + text + good[8 + n:])   # offsets past the buffer


class ModelFileRoundTrip(TmpDir):
    def nets(self):
        return OrderedDict([
            ("adf", perturb(AdfNet({"emg_channels": 8, "quat_channels": 4, "classes": CLASSES,
                                    "hidden": 16, "fusion": "dual"}))),
            ("mcf.CG", perturb(McfNet({"gesture": "CG", "emg_channels": 8, "lstm_hidden": 16}))),
            ("mcf.SG", perturb(McfNet({"gesture": "SG", "emg_channels": 8, "lstm_hidden": 16,
                                       "fusion": "emg_only", "attention": False}))),
            ("zupt", perturb(StationarityMlp())),
        ])

    def test_round_trip_equal_outputs(self):
        nets = self.nets()
        p = self.path("m.safetensors")
        save_model(p, nets, {}, WINDOW, CALIBRATION, "relative")
        loaded = load_model(p)
        self.assertEqual(list(loaded), list(nets))
        emg = torch.randn(3, 8, 15) * 40
        quat = unit_quats(3, 15)
        with torch.no_grad():
            self.assertTrue(torch.equal(nets["adf"](emg, quat), loaded["adf"](emg, quat)))
            seq_e, seq_q = torch.randn(2, 4, 8, 15) * 40, unit_quats(2, 4, 15)
            for g in ("mcf.CG", "mcf.SG"):
                a, (ha, ca) = nets[g](seq_e, seq_q)
                b, (hb, cb) = loaded[g](seq_e, seq_q)
                self.assertTrue(torch.equal(a, b) and torch.equal(ha, hb) and torch.equal(ca, cb), g)
            imu = torch.randn(5, 36)
            self.assertTrue(torch.equal(nets["zupt"](imu), loaded["zupt"](imu)))
        for prefix in nets:
            sa, sb = nets[prefix].state_dict(), loaded[prefix].state_dict()
            self.assertEqual(list(sa), list(sb))
            for k in sa:
                self.assertTrue(torch.equal(sa[k], sb[k]), prefix + "." + k)

    def test_every_adf_variant(self):
        for fusion in ("dual", "data", "feature", "emg_only"):
            for att in (True, False):
                net = perturb(AdfNet({"emg_channels": 8, "classes": CLASSES[:3], "hidden": 8,
                                      "fusion": fusion, "attention": att}))
                p = self.path("adf_%s_%d.safetensors" % (fusion, att))
                save_model(p, {"adf": net}, {}, WINDOW, CALIBRATION, "paper")
                got = load_model(p)["adf"]
                x, q = torch.randn(2, 8, 7), unit_quats(2, 7)
                with torch.no_grad():
                    self.assertTrue(torch.equal(net(x, q), got(x, q)), (fusion, att))

    def test_file_contents(self):
        nets = self.nets()
        p = self.path("m.safetensors")
        save_model(p, nets, {}, WINDOW, CALIBRATION, "relative")
        tensors, md = read_safetensors(p)
        self.assertEqual(list(md), ["midhmi"])
        meta = json.loads(md["midhmi"])
        self.assertEqual(meta["format"], 1)
        self.assertEqual(meta["networks"]["adf"]["type"], "adfnet")
        self.assertEqual(meta["networks"]["adf"]["classes"], CLASSES)
        self.assertEqual(meta["networks"]["mcf.CG"]["gesture"], "CG")
        self.assertEqual(meta["networks"]["zupt"], {"type": "stationarity_mlp"})
        self.assertEqual(meta["window"], WINDOW)
        self.assertEqual(meta["wrist"], "relative")
        self.assertEqual(tensors["adf.fe_data.blocks.0.bn1.num_batches_tracked"].dtype, np.int64)
        self.assertEqual(tensors["adf.fe_data.blocks.0.conv1.weight"].dtype, np.float32)
        for name in ("adf.fusion_weight", "adf.norm.emg_min", "adf.att_data.enc.weight",
                     "mcf.CG.tatt_emg.conv.weight", "mcf.CG.fuse1.weight", "mcf.CG.lstm.weight_ih_l0",
                     "mcf.CG.out.weight", "mcf.CG.norm.force_scale", "zupt.fc1.weight", "zupt.norm.std"):
            self.assertIn(name, tensors)
        self.assertNotIn("mcf.SG.tatt_emg.conv.weight", tensors)
        self.assertNotIn("mcf.SG.fe_quat.blocks.0.conv1.weight", tensors)

    def rewrite(self, src, dst, edit):
        tensors, md = read_safetensors(src)
        edit(tensors)
        write_safetensors(dst, tensors, md)

    def test_strict_load_rejects_missing_and_extra(self):
        nets = self.nets()
        p = self.path("m.safetensors")
        save_model(p, nets, {}, WINDOW, CALIBRATION, "relative")

        q = self.path("missing.safetensors")
        self.rewrite(p, q, lambda t: t.pop("mcf.CG.lstm.bias_hh_l0"))
        with self.assertRaisesRegex(ModelFileError, "missing tensor 'mcf.CG.lstm.bias_hh_l0'"):
            load_model(q)

        q = self.path("extra.safetensors")
        self.rewrite(p, q, lambda t: t.__setitem__("adf.att_emg.enc.weight", np.zeros((2, 8), np.float32)))
        with self.assertRaisesRegex(ModelFileError, "extra tensor 'adf.att_emg.enc.weight'"):
            load_model(q)
        modules, _, extra = load_model_file(q, allow_extra=True)
        self.assertEqual(list(extra), ["adf.att_emg.enc.weight"])

        q = self.path("shape.safetensors")
        self.rewrite(p, q, lambda t: t.__setitem__("zupt.fc2.bias", np.zeros(127, np.float32)))
        with self.assertRaisesRegex(ModelFileError, "zupt.fc2.bias.*shape"):
            load_model(q)

        q = self.path("dtype.safetensors")
        self.rewrite(p, q, lambda t: t.__setitem__("zupt.fc2.bias", np.zeros(128, np.float64)))
        with self.assertRaisesRegex(ModelFileError, "zupt.fc2.bias.*dtype"):
            load_model(q)

    def test_torch_strict_load_state_dict(self):
        # The contract's promise: load_state_dict(strict=True) from the file's tensors.
        nets = self.nets()
        p = self.path("m.safetensors")
        save_model(p, nets, {}, WINDOW, CALIBRATION, "relative")
        tensors, _ = read_safetensors(p)
        fresh = McfNet({"gesture": "CG", "emg_channels": 8, "lstm_hidden": 16})
        sd = {k[len("mcf.CG."):]: torch.from_numpy(v) for k, v in tensors.items() if k.startswith("mcf.CG.")}
        fresh.load_state_dict(sd, strict=True)
        sd.pop("out.bias")
        with self.assertRaises(RuntimeError):
            fresh.load_state_dict(sd, strict=True)

    def test_prefix_must_match(self):
        net = McfNet({"gesture": "CG", "emg_channels": 8})
        with self.assertRaises(ModelFileError):
            save_model(self.path("x.safetensors"), {"mcf.SG": net}, {}, WINDOW, CALIBRATION, "relative")


class Canonicalisation(unittest.TestCase):
    def test_sign_flip_invariance(self):
        torch.manual_seed(3)
        q = unit_quats(2, 9)
        c = canonical_quaternions(q)
        self.assertTrue(bool((c[:, 0] >= 0).all()))
        self.assertTrue(torch.equal(c, canonical_quaternions(-q)))
        net = perturb(AdfNet({"emg_channels": 8, "classes": CLASSES, "hidden": 16}))
        x = torch.randn(2, 8, 9) * 30
        with torch.no_grad():
            self.assertTrue(torch.equal(net(x, q), net(x, -q)))


@unittest.skipUnless(os.path.isdir(FIXTURES), "no tests/fixtures")
class CommittedFixtures(unittest.TestCase):
    def test_network_fixtures_reproduce(self):
        names = sorted(f for f in os.listdir(FIXTURES)
                       if f.startswith(("adf_", "mcf_", "zupt_")) and f.endswith(".safetensors"))
        self.assertGreaterEqual(len(names), 13)
        for f in names:
            modules, meta, extra = load_model_file(os.path.join(FIXTURES, f), allow_extra=True)
            (prefix, m), = modules.items()
            ins = {k[6:]: torch.from_numpy(v) for k, v in extra.items() if k.startswith("input.")}
            with torch.no_grad():
                if isinstance(m, AdfNet):
                    out = {"logits": m(ins["emg"], ins["quat"])}
                elif isinstance(m, McfNet):
                    force, (h, c) = m(ins["emg"], ins["quat"], (ins["h0"], ins["c0"]))
                    out = {"force": force, "h_n": h, "c_n": c,
                           "force_zero_state": m(ins["emg"], ins["quat"])[0]}
                else:
                    out = {"logits": m(ins["imu"])}
            for k, v in out.items():
                np.testing.assert_allclose(v.numpy(), extra["expected.f32." + k], rtol=1e-5, atol=1e-5,
                                           err_msg=f + " " + k)
                np.testing.assert_allclose(v.double().numpy(), extra["expected.f64." + k], rtol=1e-4,
                                           atol=1e-4, err_msg=f + " " + k)

    def test_model_small(self):
        modules = load_model(os.path.join(FIXTURES, "model_small.safetensors"))
        self.assertEqual(list(modules), ["adf", "mcf.CG", "mcf.SG", "zupt"])


if __name__ == "__main__":
    unittest.main()
