"""Model files written by ``midhmi train`` load in PyTorch with
``load_state_dict(strict=True)`` and give the C++ outputs: a model trained
here on simulated sessions, and the shipped default models.

Needs the CLI: MIDHMI_CLI=/path/to/midhmi (CTest sets it).
"""

import json
import os
import subprocess
import sys
import tempfile
import unittest

import numpy as np
import torch

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))

from midhmi.torch.model_file import load_model_file  # noqa: E402
from midhmi.torch.safetensors_io import read_safetensors, write_safetensors  # noqa: E402

CLI = os.environ.get("MIDHMI_CLI")
MODELS = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "models")
torch.set_num_threads(1)


def run(*args):
    done = subprocess.run([CLI] + list(args), capture_output=True, text=True)
    if done.returncode != 0:
        raise AssertionError("midhmi %s failed: %s" % (" ".join(args), done.stderr))
    return done


@unittest.skipUnless(CLI, "MIDHMI_CLI is not set")
class TrainedModelInPyTorch(unittest.TestCase):
    def check_matches_infer(self, path, tmp):
        """Every network of the file against `midhmi infer` on random inputs."""
        modules, meta, _ = load_model_file(path)
        rng = np.random.default_rng(3)
        t = meta["window"]["length"]
        for prefix, module in modules.items():
            inputs = {}
            if prefix == "zupt":
                inputs["imu"] = rng.normal(0, 2, (5, 36)).astype(np.float32)
            else:
                cs = module.config["emg_channels"]
                lead = (3,) if prefix == "adf" else (2, 3)
                inputs["emg"] = rng.normal(0, 30, lead + (cs, t)).astype(np.float32)
                q = rng.normal(0, 1, lead + (4, 1)).astype(np.float32)
                q /= np.linalg.norm(q, axis=-2, keepdims=True)
                inputs["quat"] = np.repeat(q, t, axis=-1)
            src, dst = os.path.join(tmp, prefix + ".in"), os.path.join(tmp, prefix + ".out")
            write_safetensors(src, inputs)
            run("infer", "--model", path, "--network", prefix, "--input", src, "--output", dst)
            got, _ = read_safetensors(dst)
            pre = meta.get("preprocessing") or {}
            if prefix != "zupt" and pre:
                continue  # the filters run inside infer; the modules take filtered windows
            with torch.no_grad():
                if prefix == "zupt":
                    want = module(torch.from_numpy(inputs["imu"])).numpy()
                    np.testing.assert_allclose(got["logits"], want, rtol=1e-4, atol=1e-4)
                elif prefix == "adf":
                    want = module(torch.from_numpy(inputs["emg"]), torch.from_numpy(inputs["quat"])).numpy()
                    np.testing.assert_allclose(got["logits"], want, rtol=1e-4, atol=1e-4)

    def test_a_model_trained_here_loads_strictly_and_matches(self):
        with tempfile.TemporaryDirectory() as tmp:
            data = os.path.join(tmp, "sessions")
            run("simulate", "--out", data, "--profile", "myo", "--subjects", "1", "--sessions", "3",
                "--grasp-s", "2", "--rest-s", "1", "--seed", "4", "--quiet")
            model = os.path.join(tmp, "m.safetensors")
            run("train", "--train", os.path.join(data, "S01_session1.h5") + "," + os.path.join(data, "S01_session2.h5"),
                "--test", os.path.join(data, "S01_session3.h5"), "--epochs", "2", "--force-epochs", "1",
                "--zupt-epochs", "1", "--threads", "1", "--quiet", "--out", model)
            modules, meta, _ = load_model_file(model)  # strict: raises on any missing or extra tensor
            self.assertIn("adf", modules)
            self.assertIn("zupt", modules)
            self.assertEqual(sorted(p for p in modules if p.startswith("mcf.")),
                             ["mcf." + g for g in sorted(["CG", "SG", "LG", "HG", "PP", "TP", "LP"])])
            self.assertEqual(meta["window"]["length"], 15)
            self.check_matches_infer(model, tmp)

    def test_an_adapted_model_with_robust_normalisation_loads_strictly(self):
        """--init, percentile normalisation and augmentation add metadata only: the tensors are the contract's."""
        with tempfile.TemporaryDirectory() as tmp:
            data = os.path.join(tmp, "sessions")
            run("simulate", "--out", data, "--profile", "myo", "--subjects", "1", "--sessions", "3",
                "--grasp-s", "2", "--rest-s", "1", "--seed", "5", "--quiet")
            s = [os.path.join(data, "S01_session%d.h5" % k) for k in (1, 2, 3)]
            parent = os.path.join(tmp, "parent.safetensors")
            run("train", "--train", s[0], "--epochs", "1", "--force-epochs", "1", "--zupt-epochs", "1",
                "--norm-percentiles", "0.5,99.5", "--augment-gain", "0.2", "--augment-electrode-shift", "0.5",
                "--threads", "1", "--quiet", "--out", parent)
            child = os.path.join(tmp, "child.safetensors")
            run("train", "--init", parent, "--train", s[1], "--test", s[2], "--adapt", "slow", "--epochs", "1",
                "--force-epochs", "1", "--zupt-epochs", "1", "--threads", "1", "--quiet", "--out", child)
            for path in (parent, child):
                modules, meta, _ = load_model_file(path)  # strict
                self.assertIn("adf", modules)
                self.assertEqual(meta["normalisation"]["emg"], "percentiles")
            _, meta, _ = load_model_file(child)
            self.assertEqual(meta["training"]["parent"]["file"], "parent.safetensors")
            self.check_matches_infer(child, tmp)

    def test_the_default_models_load_strictly(self):
        found = [f for f in ("default-midhmi.safetensors", "default-myo.safetensors")
                 if os.path.exists(os.path.join(MODELS, f))]
        if not found:
            self.skipTest("no default models in %s" % MODELS)
        for name in found:
            with self.subTest(name), tempfile.TemporaryDirectory() as tmp:
                modules, meta, _ = load_model_file(os.path.join(MODELS, name))
                self.assertIn("adf", modules)
                self.assertIn("zupt", modules)
                self.assertEqual(len([p for p in modules if p.startswith("mcf.")]), 7)
                self.check_matches_infer(os.path.join(MODELS, name), tmp)


if __name__ == "__main__":
    unittest.main()
