"""Units, converted once: the knowledge base is in inches and pounds, PyBullet in SI."""

from __future__ import annotations

import numpy as np

METRES_PER_INCH = 0.0254
KG_PER_POUND = 0.45359237
NEWTONS_PER_POUND_FORCE = 4.4482216
KG_PER_M3_PER_LB_PER_IN3 = KG_PER_POUND / METRES_PER_INCH ** 3


def metres(inches):
    """Inches (a number, a sequence of numbers or a numpy array) in metres (a number or a list)."""
    if isinstance(inches, (int, float)):
        return inches * METRES_PER_INCH
    if isinstance(inches, np.ndarray):   # one product: the hands' drives convert a goal every tick
        return (inches * METRES_PER_INCH).tolist()
    return [value * METRES_PER_INCH for value in inches]


def inches(metres_):
    """Metres (a number or a sequence) in inches."""
    if isinstance(metres_, (int, float)):
        return metres_ / METRES_PER_INCH
    return [value / METRES_PER_INCH for value in metres_]


def newtons(pounds_force: float) -> float:
    """Pounds-force in newtons."""
    return pounds_force * NEWTONS_PER_POUND_FORCE


def density_si(pounds_per_cubic_inch: float) -> float:
    """lb/in^3 in kg/m^3."""
    return pounds_per_cubic_inch * KG_PER_M3_PER_LB_PER_IN3
