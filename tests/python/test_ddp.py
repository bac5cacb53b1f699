"""PyTorch's distributed training on midhmi data: two CPU processes with
gloo under torchrun train on simulated sessions, end with the same
networks, and the file they write loads strictly in midhmi.torch and in
the Decoder, which computes from it what PyTorch computes."""

import json
import os
import subprocess
import sys

import numpy as np
import pytest

import midhmi

pytestmark = pytest.mark.ddp


def torchrun(myo_sessions, out, *extra):
    """Two CPU processes (gloo) training on three sessions, validating on a fourth."""
    torch = pytest.importorskip("torch")
    if not torch.distributed.is_available() or not torch.distributed.is_gloo_available():
        pytest.skip("this PyTorch has no gloo backend")
    env = dict(os.environ, OMP_NUM_THREADS="1")
    # Debian 12's torchrun (PyTorch 1.13 on Python 3.11) misreads its own
    # default "--redirects 0 --tee 0"; 1 (stdout) works and changes nothing here.
    cmd = [sys.executable, "-m", "torch.distributed.run", "--standalone", "--nproc_per_node", "2", "--redirects", "1", "--tee", "1",
           "--log_dir", str(out / "logs"), "-m", "midhmi.torch.ddp",
           "--train", ",".join(myo_sessions[:3]), "--val", myo_sessions[3], "--out", str(out / "model.safetensors"),
           "--report", str(out / "report"), "--epochs", "8", "--force-epochs", "2", "--hidden", "32", "--lstm-hidden", "16",
           "--lr", "3e-3", "--threads", "1", "--seed", "5", *extra]
    done = subprocess.run(cmd, capture_output=True, text=True, env=env, timeout=300)
    assert done.returncode == 0, done.stdout + done.stderr
    return out, done


@pytest.fixture(scope="module")
def trained(myo_sessions, tmp_path_factory):
    return torchrun(myo_sessions, tmp_path_factory.mktemp("ddp"))


@pytest.fixture(scope="module")
def streamed(myo_sessions, tmp_path_factory):
    """The same job reading the recordings one at a time (midhmi.torch.stream)."""
    return torchrun(myo_sessions, tmp_path_factory.mktemp("ddp_stream"), "--stream", "--shuffle-buffer", "256")


def test_the_two_processes_agree(trained):
    out, _ = trained
    ranks = [json.loads((out / "report" / ("rank%d.json" % r)).read_text()) for r in (0, 1)]
    assert [r["rank"] for r in ranks] == [0, 1] and all(r["world_size"] == 2 for r in ranks)
    assert ranks[0]["digest"] == ranks[1]["digest"]
    assert ranks[0]["networks"] == ranks[1]["networks"]
    # Each took its share of the windows; both saw all of them over the epochs.
    assert ranks[0]["train_windows"] == ranks[1]["train_windows"] > 0


def test_the_gesture_network_learns(trained):
    out, done = trained
    adf = json.loads((out / "report" / "rank0.json").read_text())["networks"]["adf"]
    losses = [e["loss"] for e in adf["epochs"]]
    assert len(losses) == 8 and losses[-1] < 0.8 * losses[0], losses
    assert "adf        epoch   8/8" in done.stderr  # the progress lines
    assert adf["validation"] > 1.5 / 8  # well above chance over eight classes


def test_the_file_loads_strictly_and_decodes_as_pytorch_computes(trained, myo_sessions):
    import torch
    from midhmi.torch.model_file import load_model_file

    out, _ = trained
    path = out / "model.safetensors"
    modules, meta, extra = load_model_file(str(path))  # strict: every tensor, nothing more
    assert not extra and list(modules)[0] == "adf" and len([p for p in modules if p.startswith("mcf.")]) == 7
    assert meta["window"] == {"rate_hz": 200.0, "length": 15, "step": 8} and meta["preprocessing"] == {}
    assert midhmi.model_metadata(path)["networks"]["adf"]["classes"] == modules["adf"].classes
    d = midhmi.Decoder(path)
    decoded = d.decode(myo_sessions[4])
    assert len(decoded["t"]) > 0 and decoded["valid"][:-1].all()  # the last window outlasts the IMUs
    # The Decoder's windows of that recording are TrainingSet's: PyTorch's
    # ADF-Net on them gives the Decoder's probabilities.
    w = midhmi.TrainingSet(train=[myo_sessions[4]], no_force=True).windows("train")
    at = np.searchsorted(decoded["t"], w["t_end"])
    assert np.array_equal(decoded["t"][at], w["t_end"])
    with torch.no_grad():
        p = torch.softmax(modules["adf"](torch.from_numpy(w["emg"]), torch.from_numpy(w["quat"])), dim=1).numpy()
    ours = np.stack([decoded["p_" + c] for c in d.class_names], axis=1)[at]
    np.testing.assert_allclose(ours, p, atol=2e-5)


def test_a_streamed_job_agrees_learns_and_writes_a_strict_file(streamed, trained, myo_sessions):
    from midhmi.torch.model_file import load_model_file
    out, done = streamed
    ranks = [json.loads((out / "report" / ("rank%d.json" % r)).read_text()) for r in (0, 1)]
    assert ranks[0]["digest"] == ranks[1]["digest"] and all(r["streamed"] for r in ranks)
    # Every window of the three sessions trains (no tails held out: the validation is the fourth session).
    in_memory = json.loads((trained[0] / "report" / "rank0.json").read_text())
    assert ranks[0]["train_windows"] == in_memory["train_windows"]
    assert ranks[0]["validation_windows"] == in_memory["validation_windows"]
    adf = ranks[0]["networks"]["adf"]
    losses = [e["loss"] for e in adf["epochs"]]
    assert len(losses) == 8 and losses[-1] < 0.8 * losses[0], losses
    assert adf["validation"] > 1.5 / 8
    assert "streamed" in done.stderr
    modules, meta, extra = load_model_file(str(out / "model.safetensors"))
    assert not extra and len([p for p in modules if p.startswith("mcf.")]) == 7
    # The same normalisation range as the in-memory job's: the training recordings' together.
    ref, _, _ = load_model_file(str(trained[0] / "model.safetensors"))
    assert np.array_equal(modules["adf"].norm.emg_min.numpy(), ref["adf"].norm.emg_min.numpy())
    assert np.array_equal(modules["adf"].norm.emg_max.numpy(), ref["adf"].norm.emg_max.numpy())
    assert midhmi.Decoder(out / "model.safetensors").decode(myo_sessions[4])["valid"][:-1].all()
