"""Shared fixtures of the package's tests: the command line, small
simulated recordings (written once per run), temporary folders."""

import os
import subprocess

import numpy as np
import pytest

import midhmi

CLI = os.environ.get("MIDHMI_CLI")


def pytest_configure(config):
    config.addinivalue_line("markers", "ddp: PyTorch's distributed training (needs PyTorch)")


def run_cli(*args, check=True):
    """Runs `midhmi ARGS`; the completed process (AssertionError with its stderr when it fails and `check`)."""
    if not CLI:
        pytest.skip("MIDHMI_CLI is not set (CTest sets it)")
    done = subprocess.run([CLI] + [str(a) for a in args], capture_output=True, text=True)
    if check and done.returncode != 0:
        raise AssertionError("midhmi %s failed (%d): %s" % (" ".join(map(str, args)), done.returncode, done.stderr))
    return done


@pytest.fixture(scope="session")
def myo_sessions(tmp_path_factory):
    """Five short sessions of one simulated subject, MYO profile (8 channels at 200 Hz), with every stream."""
    out = tmp_path_factory.mktemp("myo")
    run_cli("simulate", "--out", out, "--profile", "myo", "--subjects", 1, "--sessions", 5, "--grasp-s", 2,
            "--rest-s", 1, "--seed", 11, "--quiet")
    return sorted(str(p) for p in out.glob("*.h5"))


@pytest.fixture(scope="session")
def armband_session(tmp_path_factory):
    """One short simulated session of the 64-channel 2 kHz armband (the default model's preprocessing applies)."""
    out = tmp_path_factory.mktemp("armband")
    run_cli("simulate", "--out", out, "--subjects", 1, "--sessions", 1, "--grasp-s", 2, "--rest-s", 0.5, "--seed", 5, "--quiet")
    return str(next(out.glob("*.h5")))


@pytest.fixture
def rng():
    return np.random.default_rng(20240517)


def default_model(channels):
    return str(midhmi.default_model_for(channels))
