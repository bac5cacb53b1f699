"""Training from Python: midhmi.train() writes the very file `midhmi train`
writes with the same options; TrainingSet's windows are the recordings'
samples as `midhmi train` cuts them."""

import json

import numpy as np
import pytest

import midhmi
from conftest import run_cli

SMALL = dict(epochs=2, force_epochs=1, zupt_epochs=1, hidden=16, lstm_hidden=16, seed=4, threads=2)


def test_train_writes_what_the_command_line_writes(myo_sessions, tmp_path):
    s = myo_sessions
    run_cli("train", "--train", ",".join(s[:3]), "--val", s[3], "--test", s[4], "--out", tmp_path / "cli.safetensors",
            "--metrics", tmp_path / "cli.json", "--epochs", 2, "--force-epochs", 1, "--zupt-epochs", 1, "--hidden", 16,
            "--lstm-hidden", 16, "--seed", 4, "--threads", 2, "--quiet")
    epochs, notices = [], []
    m = midhmi.train(train=s[:3], validation=[s[3]], test=[midhmi.read_recording(s[4])], progress=epochs.append,
                     notice=notices.append, **SMALL)
    # The test recording given as an object is named by subject and session, not by its file: only that differs.
    cli_meta = midhmi.model_metadata(tmp_path / "cli.safetensors")
    meta = m.metadata
    assert meta["training"]["splits"]["test"] == ["S01_session5"] and cli_meta["training"]["splits"]["test"] == ["S01_session5.h5"]
    m = midhmi.train(train=s[:3], validation=[s[3]], test=[s[4]], **SMALL)
    assert m.to_bytes() == (tmp_path / "cli.safetensors").read_bytes()
    cli_metrics = json.loads((tmp_path / "cli.json").read_text())
    for k in ("gesture", "force", "stationarity", "split", "baselines"):
        assert m.metrics[k] == cli_metrics[k], k
    few = midhmi.train(train=s[:3], validation=[s[3]], test=[s[4]], baseline_windows=100, **SMALL)
    assert few.to_bytes() == m.to_bytes()  # the baselines are in the metrics only
    assert few.metrics["baselines"]["RF"]["train_windows"] == 100 < m.metrics["baselines"]["RF"]["train_windows"]
    assert few.metrics["baselines"]["RF"]["windows"] == m.metrics["baselines"]["RF"]["windows"]
    assert "baselines" not in midhmi.train(train=s[:3], test=[s[4]], no_baselines=True, **SMALL).metrics
    assert m.networks == list(cli_meta["networks"]) and "zupt" in m.networks
    # Progress after every epoch of every network.
    assert [(e["network"], e["epoch"]) for e in epochs[:3]] == [("adf", 1), ("adf", 2), ("mcf.CG", 1)]
    assert epochs[-1]["network"] == "zupt" and {"loss", "val_metric", "metric", "best", "eta_s"} <= set(epochs[0])
    assert notices == []  # nothing skipped
    m.write(tmp_path / "py.safetensors")
    assert midhmi.Decoder(tmp_path / "py.safetensors").class_names == meta["networks"]["adf"]["classes"]


def test_a_callback_s_exception_ends_the_training(myo_sessions):
    class Stop(Exception):
        pass

    def progress(report):
        raise Stop(report["network"])

    with pytest.raises(Stop, match="adf"):
        midhmi.train(train=myo_sessions[:2], progress=progress, **SMALL)


def test_options_are_the_command_line_s(myo_sessions):
    assert midhmi.TRAIN_OPTIONS["epochs"] == 50 and midhmi.TRAIN_OPTIONS["preprocessing"] == "auto"
    assert midhmi.TRAIN_OPTIONS["baseline_windows"] == 50000 and midhmi.TRAIN_OPTIONS["no_baselines"] is False
    with pytest.raises(midhmi.ConfigError, match="^train: unknown option 'epoch' \\(known: fusion, no_attention, "):
        midhmi.train(train=myo_sessions[:2], epoch=3)
    with pytest.raises(midhmi.ConfigError, match="^train: kernel must be odd and positive$"):
        midhmi.train(train=myo_sessions[:2], kernel=4)
    with pytest.raises(midhmi.ConfigError, match="^train: unknown fusion 'both'"):
        midhmi.train(train=myo_sessions[:2], fusion="both")
    with pytest.raises(midhmi.ConfigError, match="give exactly one of data= or train="):
        midhmi.train(**SMALL)
    with pytest.raises(midhmi.InputError, match="has 2 session\\(s\\): splitting 3:1:1 by session needs at least 3"):
        midhmi.train(data=myo_sessions[:2], **SMALL)


def test_the_training_windows_are_the_recordings_samples(myo_sessions):
    s = midhmi.TrainingSet(train=myo_sessions[:2], validation=[myo_sessions[2]])
    r = [midhmi.read_recording(p) for p in myo_sessions[:2]]
    assert s.classes == r[0].labels.names and s.channels == 8 and s.rate_hz == 200.0
    assert s.metadata()["preprocessing"] == {}  # 200 Hz: the sEMG as the device filtered it
    assert s.metadata()["window"] == {"rate_hz": 200.0, "length": s.window_length, "step": s.window_step} == {
        "rate_hz": 200.0, "length": 15, "step": 8}
    w = s.windows("train")
    n, t = len(w["gesture"]), s.window_length
    assert w["emg"].shape == (n, 8, t) and w["emg"].dtype == np.float32 and w["quat"].shape == (n, 4, t)
    assert set(np.unique(w["session"])) == {0, 1}
    for i in range(0, n, 37):
        e = r[w["session"][i]].emg
        first = w["first"][i]
        assert np.array_equal(w["emg"][i], e.data[first:first + t].T)
        assert w["t_end"][i] == e.t[first + t - 1]
        np.testing.assert_allclose(np.linalg.norm(w["quat"][i], axis=0), 1.0, rtol=1e-6)
    # The normalisation range of the training split.
    all_emg = np.concatenate([x.emg.data for x in r])
    np.testing.assert_array_equal(s.emg_min, all_emg.min(axis=0))
    np.testing.assert_array_equal(s.emg_max, all_emg.max(axis=0))
    seq = s.sequences("train", 2, 4)
    assert seq.shape[1] == 4 and len(seq) > 0
    assert np.all(w["gesture"][seq] == 2) and np.all(np.diff(w["first"][seq], axis=1) == s.window_step)
    assert len(s.windows("validation")["gesture"]) > 0 and s.sources["validation"] == [myo_sessions[2]]
    with pytest.raises(midhmi.ConfigError, match="unknown split 'val'"):
        s.windows("val")


def test_adapt_statistics_writes_what_the_command_line_writes(myo_sessions, tmp_path):
    """midhmi.adapt_statistics() is `midhmi adapt`: the same bytes, from a path or a Recording without labels."""
    parent = tmp_path / "parent.safetensors"
    run_cli("train", "--train", ",".join(myo_sessions[:2]), "--out", parent, "--epochs", 1, "--force-epochs", 1,
            "--zupt-epochs", 1, "--hidden", 16, "--lstm-hidden", 16, "--seed", 4, "--threads", 2, "--quiet")
    run_cli("adapt", "--model", parent, "--recording", myo_sessions[4], "--out", tmp_path / "cli.safetensors", "--quiet")
    adapted = midhmi.adapt_statistics(parent, [myo_sessions[4]])
    assert adapted == (tmp_path / "cli.safetensors").read_bytes()
    r = midhmi.read_recording(myo_sessions[4])
    r.labels = None
    unlabelled = midhmi.adapt_statistics(parent, [r])
    (tmp_path / "py.safetensors").write_bytes(unlabelled)
    meta = midhmi.model_metadata(tmp_path / "py.safetensors")
    assert meta["statistics_adaptation"]["parent"]["file"] == "parent.safetensors"
    assert meta["statistics_adaptation"]["windows"] > 100
    assert midhmi.Decoder(tmp_path / "py.safetensors").class_names == meta["networks"]["adf"]["classes"]
    with pytest.raises(midhmi.InputError, match="no recordings"):
        midhmi.adapt_statistics(parent, [])


def test_a_scratch_directory_gives_the_same_file(myo_sessions, tmp_path):
    s = myo_sessions
    (tmp_path / "scratch").mkdir()
    validation = [midhmi.read_recording(s[3])]
    memory = midhmi.train(train=s[:3], validation=validation, test=[s[4]], **SMALL)
    # Paths leave their samples in their files; a Recording object stays whole in memory.
    spilled = midhmi.train(train=s[:3], validation=validation, test=[s[4]], scratch=str(tmp_path / "scratch"), **SMALL)
    assert spilled.to_bytes() == memory.to_bytes()
    assert list((tmp_path / "scratch").iterdir()) == []
    with pytest.raises(midhmi.ConfigError, match="scratch: .* is not a directory"):
        midhmi.train(train=s[:3], scratch=str(tmp_path / "nowhere"), **SMALL)


def test_augmentation_and_normalisation_are_the_command_line_s(myo_sessions, tmp_path):
    s = myo_sessions
    run_cli("train", "--train", ",".join(s[:3]), "--val", s[3], "--out", tmp_path / "cli.safetensors", "--epochs", 1,
            "--force-epochs", 1, "--zupt-epochs", 1, "--hidden", 16, "--lstm-hidden", 16, "--seed", 4, "--threads", 2, "--quiet",
            "--augment-gain", 0.3, "--augment-noise-snr", 20, "--augment-shift", 0.02, "--norm-percentiles", "0.5,99.5",
            "--normalise-per-recording")
    m = midhmi.train(train=s[:3], validation=[s[3]], epochs=1, force_epochs=1, zupt_epochs=1, hidden=16, lstm_hidden=16, seed=4,
                     threads=2, augment_gain=0.3, augment_noise_snr=20, augment_shift=0.02, norm_percentiles=(0.5, 99.5),
                     normalise_per_recording=True)
    assert m.to_bytes() == (tmp_path / "cli.safetensors").read_bytes()
    assert m.metadata["normalisation"]["emg"] == "percentiles"
    o = midhmi.TRAIN_OPTIONS
    assert o["norm_percentiles"] == (0.0, 100.0) and o["augment_gain"] == 0.0 and o["normalise_per_recording"] is False
    with pytest.raises(midhmi.ConfigError, match="norm_percentiles: need 0 <= LO < HI <= 100"):
        midhmi.train(train=s[:2], norm_percentiles=(50, 10))
    with pytest.raises(midhmi.ConfigError, match="augmentation: the gain's sd must lie in \\[0, 2\\]"):
        midhmi.train(train=s[:2], augment_gain=-1)


def test_init_adapts_a_parent_as_the_command_line_does(myo_sessions, tmp_path):
    s = myo_sessions
    parent = tmp_path / "parent.safetensors"
    run_cli("train", "--train", ",".join(s[:3]), "--out", parent, "--epochs", 1, "--force-epochs", 1, "--zupt-epochs", 1,
            "--hidden", 16, "--lstm-hidden", 16, "--seed", 4, "--threads", 2, "--quiet")
    run_cli("train", "--train", s[3], "--init", parent, "--adapt", "slow", "--feature-lr-scale", 0.2, "--epochs", 1,
            "--force-epochs", 1, "--zupt-epochs", 1, "--seed", 5, "--threads", 2, "--quiet", "--out", tmp_path / "cli.safetensors")
    m = midhmi.train(train=[s[3]], init=parent, adapt="slow", feature_lr_scale=0.2, epochs=1, force_epochs=1, zupt_epochs=1,
                     seed=5, threads=2)
    assert m.to_bytes() == (tmp_path / "cli.safetensors").read_bytes()
    assert m.metadata["training"]["parent"]["file"] == "parent.safetensors"
    # What the parent fixes is not silently replaced: named, as on the command line but in Python's spelling.
    with pytest.raises(midhmi.ConfigError, match="^fe_blocks 1 conflicts with init .*parent.safetensors: the parent model has 2"):
        midhmi.train(train=[s[3]], init=parent, fe_blocks=1)
    with pytest.raises(midhmi.ConfigError, match="train: adapt adapts a parent model: give init="):
        midhmi.train(train=[s[3]], adapt="head")
    with pytest.raises(midhmi.ConfigError, match="unknown adaptation 'some'"):
        midhmi.train(train=[s[3]], init=parent, adapt="some")
