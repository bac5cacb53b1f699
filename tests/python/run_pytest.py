"""Runs the tests of the Python package midhmi (tests/python) under CTest:
exit 77 (skipped), with the reason, where the extension was not built or
pytest, NumPy or (with --torch) PyTorch is missing. CTest sets PYTHONPATH to
the build tree's package and MIDHMI_CLI to the command line.

    /usr/bin/python3 tests/python/run_pytest.py [--torch] [pytest arguments]
"""

import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))


def skip(reason):
    print("skipped: " + reason)
    sys.exit(77)


def main():
    args = sys.argv[1:]
    need_torch = "--torch" in args
    args = [a for a in args if a != "--torch"]
    if os.environ.get("MIDHMI_PYTHON_BUILT") == "OFF":
        skip("midhmi's Python extension was not built: CMake found no Python 3 development files or pybind11 "
             "(install python3-dev and pybind11-dev: scripts/install-deps.sh)")
    try:
        import numpy  # noqa: F401
        import pytest
    except ImportError as e:
        skip("%s (install python3-numpy and python3-pytest: scripts/install-deps.sh)" % e)
    try:
        import midhmi._midhmi  # noqa: F401
    except ImportError as e:
        skip("the extension midhmi._midhmi does not load from PYTHONPATH=%s: %s"
             % (os.environ.get("PYTHONPATH", ""), e))
    if need_torch:
        try:
            import torch  # noqa: F401
        except ImportError as e:
            skip("%s (install python3-torch: scripts/install-deps.sh --python)" % e)
    sys.exit(pytest.main(["-q", "-p", "no:cacheprovider", HERE] + args))


if __name__ == "__main__":
    main()
