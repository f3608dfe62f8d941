"""The simulation check (a later issue): executing strategies in PyBullet.

``pybullet`` is imported only inside this package, so the symbolic layer and its tests run
without a simulator.
"""
