"""The Python examples of docs/python.md run as written (in order, in one
interpreter; the worked example on a simulated session)."""

import os
import re
import subprocess
import sys

import midhmi

DOC = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "docs", "python.md")


def test_the_examples_of_docs_python_md_run(armband_session, tmp_path):
    with open(DOC) as f:
        blocks = re.findall(r"```python\n(.*?)```", f.read(), re.S)
    assert len(blocks) >= 3
    try:
        import matplotlib  # noqa: F401
    except ImportError:  # "where matplotlib is installed"
        blocks = [b for b in blocks if "matplotlib" not in b]
    code = "\n".join(b.replace("/tmp/sim/S01_session1.h5", armband_session) for b in blocks)
    # This package, wherever the tests import it from.
    env = dict(os.environ, MPLBACKEND="Agg", PYTHONPATH=os.path.dirname(os.path.dirname(os.path.abspath(midhmi.__file__))))
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=str(tmp_path), env=env, timeout=300)
    assert done.returncode == 0, done.stderr
    assert "Recording(P7/s1: emg, hand_imu, labels)" in done.stdout
    assert "['MAV_ch0', 'MAV_ch1', 'MAV_ch2'] 1.0" in done.stdout
