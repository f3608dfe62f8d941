"""The simulation check: executing strategies in PyBullet, and learning from simulated trials.

``pybullet`` is imported only inside this package, so the symbolic layer and its tests run
without a simulator. Its import prints a banner on standard output, which would break
``--json``: it is imported here first, once, with standard output sent to standard error.
"""

import os
import sys


def _import_pybullet_quietly() -> None:
    sys.stdout.flush()
    saved = os.dup(1)
    try:
        os.dup2(2, 1)
        import importlib

        importlib.import_module("pybullet")  # cached for every module of the package
    finally:
        sys.stdout.flush()
        os.dup2(saved, 1)
        os.close(saved)


_import_pybullet_quietly()
