"""Tool geometry: the cutter as a rigid polygon (physics.md section 4)."""

from __future__ import annotations

import numpy as np

from . import _validate as check


def wedge_polygon(tip, length: float, rake_angle: float = 15.0, tip_angle: float = 60.0) -> np.ndarray:
    """Vertices (3, 2) m of a wedge cutter moving in +x with its tip at `tip` (m).

    The rake face, which meets the rock, leans back `rake_angle` degrees from the vertical (the
    surface normal); the clearance face follows `tip_angle` degrees further round. The paper's wedge
    (tip angle 60, axis at 45 degrees to the surface) has a 15-degree rake. Both faces are `length` m
    long.
    """
    tip = check.points("tip", [tip], 1)[0]
    length = check.positive("length", length, "m")
    rake = np.radians(90.0 + check.in_range("rake_angle", rake_angle, -90.0, 90.0, "degrees"))
    clearance = rake + np.radians(check.in_range("tip_angle", tip_angle, 0.0, 180.0, "degrees"))
    return np.array([
        tip,
        tip + length * np.array([np.cos(rake), np.sin(rake)]),
        tip + length * np.array([np.cos(clearance), np.sin(clearance)]),
    ])
