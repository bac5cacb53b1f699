"""Runs python/tests under CTest: exit 77 (skipped) where Debian's PyTorch is absent.

    /usr/bin/python3 python/tests/run_tests.py
"""

import os
import sys
import unittest

try:
    import torch  # noqa: F401
    import numpy  # noqa: F401
except ImportError as e:
    print("skipped: %s (install python3-torch: scripts/install-deps.sh --python)" % e)
    sys.exit(77)

here = os.path.dirname(os.path.abspath(__file__))
suite = unittest.defaultTestLoader.discover(here)
result = unittest.TextTestRunner(verbosity=2).run(suite)
sys.exit(0 if result.wasSuccessful() else 1)
