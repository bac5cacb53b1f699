"""The package installed by `cmake --install` loads in a fresh interpreter
from the install alone (its libraries found through its own RPATH) and
computes what the build tree computes."""

import json
import os
import subprocess
import sys

import numpy as np
import pytest

import midhmi

SCRIPT = r"""
import json, sys
import midhmi
maps = open("/proc/self/maps").read().split()
libs = sorted({p for p in maps if "libmidhmi_" in p})
d = midhmi.Decoder(sys.argv[1])
out = d.decode(sys.argv[2])
print(json.dumps({"package": midhmi.__file__, "extension": midhmi._midhmi.__file__, "libs": libs,
                  "version": midhmi.__version__, "grip_force": out["grip_force"].tolist(), "hand_px": out["hand_px"].tolist()}))
"""


def test_the_installed_package_loads_alone(tmp_path, myo_sessions):
    build, cmake = os.environ.get("MIDHMI_BUILD_DIR"), os.environ.get("MIDHMI_CMAKE")
    if not build or not cmake:
        pytest.skip("MIDHMI_BUILD_DIR and MIDHMI_CMAKE are not set (CTest sets them)")
    prefix = tmp_path / "prefix"
    done = subprocess.run([cmake, "--install", build, "--prefix", str(prefix)], capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    packages = [p.parent.parent for p in prefix.glob("lib/python3*/*-packages/midhmi/__init__.py")]
    assert len(packages) == 1, list(prefix.rglob("__init__.py"))
    assert list((packages[0] / "midhmi").glob("_midhmi*.so")) and (packages[0] / "midhmi" / "torch" / "adfnet.py").exists()
    model = prefix / "share" / "midhmi" / "models" / "default-myo.safetensors"
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "LD_LIBRARY_PATH", "MIDHMI_BUILD_DIR")}
    env["PYTHONPATH"] = str(packages[0])
    done = subprocess.run([sys.executable, "-c", SCRIPT, str(model), myo_sessions[0]], capture_output=True, text=True, env=env,
                          cwd=str(tmp_path))
    assert done.returncode == 0, done.stderr
    got = json.loads(done.stdout)
    assert got["package"].startswith(str(packages[0])) and got["extension"].startswith(str(packages[0]))
    assert got["libs"] and all(p.startswith(str(prefix)) for p in got["libs"]), got["libs"]
    assert got["version"] == midhmi.__version__
    here = midhmi.Decoder(str(midhmi.default_model_for(8))).decode(myo_sessions[0])
    assert np.array_equal(got["grip_force"], here["grip_force"]) and np.array_equal(got["hand_px"], here["hand_px"])
