"""The package itself: its exceptions, PyTorch imported only when
midhmi.torch is used, and long calls that let other threads run."""

import os
import subprocess
import sys
import threading
import time

import pytest

import midhmi


def test_the_exceptions_are_python_s_kinds():
    assert issubclass(midhmi.Error, RuntimeError)
    for e in (midhmi.InputError, midhmi.ConfigError):
        assert issubclass(e, midhmi.Error) and issubclass(e, ValueError)
    with pytest.raises(ValueError):
        midhmi.feature_group("nothing")


def test_import_midhmi_does_not_import_torch():
    code = ("import sys, midhmi; assert 'torch' not in sys.modules, 'torch imported'; "
            "import importlib.util as u; "
            "print(u.find_spec('torch') is not None and midhmi.torch.AdfNet.__name__)")
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=dict(os.environ))
    assert done.returncode == 0, done.stderr
    assert done.stdout.strip() in ("AdfNet", "False")  # midhmi.torch loads on first use where PyTorch is installed


def test_a_decode_lets_other_threads_run(armband_session):
    d = midhmi.Decoder(str(midhmi.default_model_for(64)))
    ticks, stop = [], threading.Event()

    def count():
        while not stop.is_set():
            ticks.append(time.perf_counter())
            time.sleep(0.001)

    other = threading.Thread(target=count)
    other.start()
    try:
        start = time.perf_counter()
        d.decode(armband_session)
        end = time.perf_counter()
    finally:
        stop.set()
        other.join()
    # Holding the GIL, the decode would not let the other thread in at all.
    assert any(start < t < end for t in ticks)
