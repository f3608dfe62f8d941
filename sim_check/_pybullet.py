"""``pybullet``, imported once with its banner kept off standard output.

pybullet prints its build time on standard output when imported, which would break
``manip ... --json``; every module of the package imports it from here.
"""

import importlib
import os
import sys


def _import_quietly():
    sys.stdout.flush()
    saved = os.dup(1)
    try:
        os.dup2(2, 1)  # the banner goes to standard error
        return importlib.import_module("pybullet")
    finally:
        sys.stdout.flush()
        os.dup2(saved, 1)
        os.close(saved)


pb = _import_quietly()
