"""Strain gauges read from the particles' positions in the lab tests (physics.md section 3): the
specimen's width at mid-height, the widening of a band of particles, and the shortening between
two bands, an extensometer's. Positions in m; strains dimensionless."""

from __future__ import annotations

import math

import numpy as np


def width_at_mid_height(x: np.ndarray, r: np.ndarray, y_mid: float, band: float) -> float:
    """Width of the specimen in the band |y - y_mid| < band: between the mean outer edges of the
    three outermost particles on each side, m."""
    inside = np.abs(x[:, 1] - y_mid) < band
    left = np.sort(x[inside, 0] - r[inside])[:3].mean()
    right = np.sort(x[inside, 0] + r[inside])[-3:].mean()
    return right - left


def lateral_strain(x: np.ndarray, x0: np.ndarray, inside: np.ndarray) -> float:
    """Widening strain (positive) of the particles `inside` (indices) from positions `x0` to `x`
    (m): the slope d u_x / d x of the least-squares fit u_x = a + b x + c y of their displacements,
    a strain gauge as wide as the specimen. A fit over every particle of the band, where the
    outermost grains alone would be read by one of them shifting (Poisson's ratios past 0.5 in
    benchmarks/RESULTS.md, "Young's modulus between the platens and inside the specimen"); the c y
    term takes out a rotation or shear of the band, the a term its drift."""
    design = np.column_stack([np.ones(len(inside)), x0[inside, 0], x0[inside, 1]])
    fit, _, rank, _ = np.linalg.lstsq(design, x[inside, 0] - x0[inside, 0], rcond=None)
    # Fewer than three particles, or all in a line: no plane through them, no strain to read.
    return float(fit[1]) if rank == 3 else math.nan


def gauge_bands(x: np.ndarray, y_mid: float, offset: float, r_max: float) -> tuple[np.ndarray, np.ndarray]:
    """The particles (centres `x`, m) whose centres lie within one largest radius `r_max` of the
    heights `y_mid` -/+ `offset` (m): the lower and upper bands an extensometer's strain is read
    between, far enough from the platens that their contacts and the seating of the specimen's
    ends do not enter it."""
    return tuple(np.flatnonzero(np.abs(x[:, 1] - (y_mid + s * offset)) < r_max) for s in (-1, 1))


def gauge_strain(x: np.ndarray, x0: np.ndarray, bands: tuple[np.ndarray, np.ndarray]) -> float:
    """Shortening between the mean heights of the two `bands` (particle indices) at positions `x`
    against those at `x0` (m), over the initial distance between them (shortening positive)."""
    lower, upper = bands
    length0 = x0[upper, 1].mean() - x0[lower, 1].mean()
    return float(1.0 - (x[upper, 1].mean() - x[lower, 1].mean()) / length0)
