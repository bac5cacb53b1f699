"""examples/python/decode_and_plot.py runs as docs/python.md shows it."""

import os
import subprocess
import sys

import midhmi

EXAMPLE = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "examples", "python", "decode_and_plot.py")


def test_the_example_runs_as_written(armband_session, tmp_path):
    env = dict(os.environ, PYTHONPATH=os.path.dirname(os.path.dirname(os.path.abspath(midhmi.__file__))))
    done = subprocess.run([sys.executable, EXAMPLE, armband_session, "--out", str(tmp_path / "plots")], capture_output=True,
                          text=True, timeout=300, env=env, cwd=str(tmp_path))
    assert done.returncode == 0, done.stderr
    for line in ("decoded ", "gesture CA", "q_offset", "HTD + LDA"):
        assert line in done.stdout, done.stdout
    try:
        import matplotlib  # noqa: F401
    except ImportError:
        assert "matplotlib is not installed: no plots" in done.stdout
    else:
        assert (tmp_path / "plots" / "decode.png").stat().st_size > 0
        assert (tmp_path / "plots" / "trajectory.png").stat().st_size > 0
