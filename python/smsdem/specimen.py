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


def _overlap_strain(x: np.ndarray, r: np.ndarray) -> np.ndarray:
    """Overlap over the sum of radii of every touching pair, dimensionless."""
    from . import _core

    p = _core.pairs_within(x, r, 0.0)
    d = np.linalg.norm(x[p[:, 0]] - x[p[:, 1]], axis=1)
    return 1.0 - d / (r[p[:, 0]] + r[p[:, 1]])


def pack_rectangle(
    width: float,
    height: float,
    r_min: float,
    r_max: float,
    *,
    porosity: float = 0.16,
    seed: int = 0,
    stages: int = 8,
    steps_per_stage: int = 2000,
    max_overlap: float = 1e-4,
    threads: int | None = None,
) -> tuple[np.ndarray, np.ndarray]:
    """A dense random packing of disks in a `width` x `height` rectangle (m) with its lower-left
    corner at the origin, by radius expansion (PFC's material genesis, first version).

    Radii are drawn uniform in [r_min, r_max] (m), as many as fill the box to the 2D `porosity`
    (dimensionless); the disks are placed at random with shrunken radii, then grown in `stages`
    steps back to full size inside four frictionless walls, relaxing `steps_per_stage` steps with
    local damping after each. Where that over-fills the box, all radii then shrink by a common factor
    until the mean overlap of touching pairs is below `max_overlap` (a fraction of the sum of their
    radii), so that little stress is locked in; the porosity rises by about twice that shrinkage.
    Returns (positions (n, 2) m, radii (n,) m). Seeded and reproducible.
    """
    from .materials import LinearContact
    from .simulation import Simulation

    w, h = check.positive("width", width, "m"), check.positive("height", height, "m")
    lo, hi = check.positive("r_min", r_min, "m"), check.positive("r_max", r_max, "m")
    if hi < lo:
        raise ValueError(f"r_max: must be >= r_min ({lo} m), got {hi} m")
    if min(w, h) < 4 * hi:
        raise ValueError(f"width, height: a {w} x {h} m box is too small for disks of radius up to {hi} m")
    phi = 1.0 - check.in_range("porosity", porosity, 0.1, 1.0, "-")
    mean_area = np.pi * (hi**3 - lo**3) / (3 * (hi - lo)) if hi > lo else np.pi * lo**2
    n = int(round(phi * w * h / mean_area))
    rng = np.random.default_rng(seed)
    radii = rng.uniform(lo, hi, n)
    x = rng.uniform([hi, hi], [w - hi, h - hi], size=(n, 2))
    box = [[0, 0], [w, 0], [w, h], [0, h]]
    contact = LinearContact(modulus=1e8, friction=0.0)

    def relax(x, r):
        sim = Simulation.from_particles(x, r, density=2650.0, contact=contact, damping=0.7, threads=threads)
        for k in range(4):
            sim.add_wall([box[k], box[(k + 1) % 4]])
        sim.step(steps_per_stage)
        return np.array(sim.positions)

    for scale in np.linspace(0.4, 1.0, stages):
        x = relax(x, radii * scale)
    for _ in range(10):
        overlap = _overlap_strain(x, radii)
        if len(overlap) == 0 or overlap.mean() < max_overlap:
            break
        radii = radii * (1.0 - overlap.mean())
        x = relax(x, radii)
    return x, radii
