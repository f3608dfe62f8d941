"""The simulation check: executing strategies in PyBullet, and learning from simulated trials.

``pybullet`` is imported only inside this package (through :mod:`sim_check._pybullet`), and
only by the modules that simulate, so the symbolic layer, its tests and ``manip navigate`` run
without a simulator.
"""

import engine  # noqa: F401,E402  (first: engine.numerics holds numpy's loops at AVX2 before numpy is imported)
