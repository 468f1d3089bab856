"""Specimen geometry helpers."""

from __future__ import annotations

import numpy as np

from . import _validate as check


def hexagonal_lattice(cols: int, rows: int, radius: float) -> np.ndarray:
    """Centres of a hexagonal lattice of touching disks of one `radius` (m): `cols` per row, odd rows
    shifted by one radius, rows sqrt(3) radii apart, the first disk at the origin. (n, 2) m."""
    r = check.positive("radius", radius, "m")
    if cols < 1 or rows < 1:
        raise ValueError(f"cols, rows: need at least one of each, got {cols} x {rows}")
    col, row = np.meshgrid(np.arange(cols), np.arange(rows))
    x = 2.0 * r * col + r * (row % 2)
    y = np.sqrt(3.0) * r * row
    return np.column_stack([x.ravel(), y.ravel()])
