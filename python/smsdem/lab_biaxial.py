"""The virtual biaxial test (physics.md section 3; the paper's Sec. 2.2): a rectangular specimen
between rigid frictionless walls, the side walls servo-controlled to the confining stress (PFC's
servo) while the platens close, the peaks of several confinements giving the Mohr-Coulomb envelope.
`smsdem.lab.biaxial` is this module's `biaxial`.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import NamedTuple

import numpy as np

from . import _validate as check
from .io import json_ready
from .lab_files import SavedToFolder
from .lab_loading import (UNFAILED, what_ran, check_loading, load_to_failure, packing_extent, rectangle_packer,
                          say, size_warning, specimen_for, still_at_peak)
from .materials import Rock
from .specimen import LAB_DAMPING, Specimen
from .strength import MohrCoulomb, mohr_coulomb_fit


class BiaxialCurve(NamedTuple):
    """One biaxial test's curves, an entry per record from the consolidated specimen: axial strain
    (shortening positive, from the platens' closure), axial stress Pa, confining stress held Pa,
    cumulative tensile and shear cracks, lateral strain (widening positive, from the side walls');
    cracks, the crack log of the test, consolidation included (Simulation.cracks); positions_at_end,
    the particles' centres when it stopped, (n, 2) m, and time_at_end, its simulated time then,
    s; failed, whether it stopped at the specimen's failure, not at its max_strain (where still
    at its peak, the peak is a lower bound)."""

    axial_strain: np.ndarray
    axial_stress: np.ndarray
    confining_stress: np.ndarray
    cracks_tensile: np.ndarray
    cracks_shear: np.ndarray
    lateral_strain: np.ndarray
    cracks: np.ndarray
    positions_at_end: np.ndarray | None = None
    time_at_end: float | None = None
    failed: bool = True


@dataclass(frozen=True, eq=False)  # arrays: `==` is identity
class BiaxialResult(SavedToFolder):
    """Virtual biaxial tests at several confining stresses: each one's peak axial stress, its curves
    (a BiaxialCurve each), and the Mohr-Coulomb envelope through the peaks; platen_speed (m/s, the
    closing speed of the two platens together). `volumetric_strain` gives the dilatancy."""

    confining_pa: list
    peak_stress_pa: list
    curves: list = field(repr=False)
    fit: MohrCoulomb | None
    platen_speed: float
    specimen: Specimen = field(repr=False)

    def volumetric_strain(self, k: int) -> np.ndarray:
        """The `k`-th test's area strain, compression positive (axial less lateral strain, 2D):
        it rises while the specimen compacts and falls where it dilates as it cracks."""
        return self.curves[k].axial_strain - self.curves[k].lateral_strain

    @property
    def lower_bound_confining_pa(self) -> list[float]:
        """The confining stresses (Pa) whose peak is a lower bound of the strength there: the test
        stopped at its max_strain still at its peak stress (lab_loading.still_at_peak)."""
        return [s3 for s3, c in zip(self.confining_pa, self.curves) if still_at_peak(c.failed, c.axial_stress)]

    def warnings(self) -> list[str]:
        """Where the peaks are not the rock's strengths: a test stopped at its max_strain still at its
        peak stress, which then bounds the envelope through it too; a specimen few grains across
        (lab_loading.size_warning)."""
        told = [] if (small := size_warning(self.specimen)) is None else [small]
        if not self.lower_bound_confining_pa:
            return told
        at = ", ".join(f"{s3 / 1e6:g}" for s3 in self.lower_bound_confining_pa)
        return [UNFAILED.format(what=f"the specimen at {at} MPa confinement",
                                strength="its peak_stress_pa is the largest stress it held (and the envelope "
                                         "fitted through it)"), *told]

    def summary(self) -> dict:
        """The derived values, as `smsdem lab biaxial` writes them to summary.json."""
        return json_ready({
            "test": "biaxial",
            **what_ran(self.specimen),
            **packing_extent(self.specimen),
            "platen_speed_m_per_s": self.platen_speed,
            "confining_pa": self.confining_pa,
            "peak_stress_pa": self.peak_stress_pa,
            "specimen_failed": [bool(c.failed) for c in self.curves],  # in the order of confining_pa
            # Each test's cracks when it stopped, in the order of confining_pa.
            "cracks_tensile": [int(c.cracks_tensile[-1]) if len(c.cracks_tensile) else 0 for c in self.curves],
            "cracks_shear": [int(c.cracks_shear[-1]) if len(c.cracks_shear) else 0 for c in self.curves],
            # The envelope's own intercept: Table 2's cohesion is the line of slope phi through the
            # uniaxial test's strength instead (mohr_coulomb_cohesion), as `calibrate` reports it.
            "envelope_cohesion_pa": None if self.fit is None else self.fit.cohesion_pa,
            "envelope_ucs_pa": None if self.fit is None else self.fit.ucs_pa,
            "friction_angle_deg": None if self.fit is None else self.fit.friction_angle_deg,
            "warnings": self.warnings(),
        })


class _Servo:
    """Moves a wall normal to itself so that the stress on it approaches a target (PFC's servo).

    The gain would remove the whole error in one update if the wall's contacts (stiffness E*/r_mean
    per unit length) were the only compliance; the specimen behind them is softer, so it removes
    less and never overshoots: v = (sigma - target) r_mean / (E* steps dt), outwards when over-stressed.
    An integral term (a fifth of the gain) carries the steady motion a dilating specimen needs, so
    that the stress does not lag behind the target while the platens load."""

    def __init__(self, wall, outward: np.ndarray, gain: float):
        self.wall, self.outward, self.gain = wall, outward, gain
        self.drift = 0.0

    def stress(self, length: float) -> float:
        return float(np.dot(self.wall.force, self.outward)) / length

    def update(self, target: float, length: float, limit: float) -> float:
        error = self.stress(length) - target
        self.drift = float(np.clip(self.drift + 0.2 * self.gain * error, -limit, limit))
        self.wall.velocity = self.outward * float(np.clip(self.drift + self.gain * error, -limit, limit))
        return error


def _biaxial_one(spec: Specimen, sigma3: float, speed: float, stop_fraction: float, max_strain: float,
                 records: int, progress: bool, threads: int | None):
    sim = spec.simulation(damping=LAB_DAMPING, threads=threads)
    x, r = spec.positions, spec.radii
    lo, hi = (x - r[:, None]).min(axis=0), (x + r[:, None]).max(axis=0)
    span = hi - lo
    walls = {
        "bottom": sim.add_wall([[lo[0] - span[0], lo[1]], [hi[0] + span[0], lo[1]]], friction=0.0),
        "top": sim.add_wall([[lo[0] - span[0], hi[1]], [hi[0] + span[0], hi[1]]], friction=0.0),
        "left": sim.add_wall([[lo[0], lo[1] - span[1]], [lo[0], hi[1] + span[1]]], friction=0.0),
        "right": sim.add_wall([[hi[0], lo[1] - span[1]], [hi[0], hi[1] + span[1]]], friction=0.0),
    }
    outward = {"bottom": np.array([0.0, -1.0]), "top": np.array([0.0, 1.0]),
               "left": np.array([-1.0, 0.0]), "right": np.array([1.0, 0.0])}
    chunk = max(1, round(0.01 * span[1] / speed / records / sim.dt))
    gain = float(r.mean()) / (spec.rock.contact.modulus * chunk * sim.dt)
    servos = {k: _Servo(w, outward[k], gain) for k, w in walls.items()}
    size = lambda: (span[0] + walls["right"].displacement[0] - walls["left"].displacement[0],
                    span[1] + walls["top"].displacement[1] - walls["bottom"].displacement[1])
    # Consolidate: all four walls servo to the confining stress.
    for _ in range(2000):
        w, h = size()
        errors = [servos[k].update(sigma3, h if k in ("left", "right") else w, 10 * speed) for k in servos]
        sim.step(chunk)
        if max(abs(e) for e in errors) < 0.01 * sigma3:
            break
    # Load: the platens close at `speed`; the side walls hold the confining stress.
    walls["bottom"].velocity, walls["top"].velocity = (0.0, 0.5 * speed), (0.0, -0.5 * speed)
    w0, h0 = size()
    closed0 = walls["bottom"].displacement[1] - walls["top"].displacement[1]
    widened = []

    def measure():
        w, h = size()
        widened.append((w - w0) / w0)
        lateral = 0.5 * (servos["left"].stress(h) + servos["right"].stress(h))
        for k in ("left", "right"):
            servos[k].update(sigma3, h, 10 * speed)
        axial = 0.5 * (servos["top"].stress(w) + servos["bottom"].stress(w))
        closed = walls["bottom"].displacement[1] - walls["top"].displacement[1] - closed0
        return closed / h0, axial, lateral

    loaded, failed = load_to_failure(sim, chunk, measure, stop_fraction, max_strain, progress)
    return BiaxialCurve(*loaded, lateral_strain=np.array(widened), cracks=sim.cracks, positions_at_end=sim.positions,
                        time_at_end=sim.time, failed=failed)


def biaxial(
    rock: Rock,
    confining=(2e6, 5e6, 8e6, 10e6),
    *,
    width: float = 0.025,
    height: float = 0.05,
    seed: int = 0,
    platen_speed: float = 0.05,
    stop_fraction: float = 0.8,
    max_strain: float = 0.03,
    records: int = 2000,
    specimen: Specimen | None = None,
    progress: bool = False,
    warn: bool = True,
    threads: int | None = None,
) -> BiaxialResult:
    """Biaxial compression of a `width` x `height` (m, each at most 1) specimen at each confining stress (Pa, one or a list; the
    paper's 2, 5, 8 and 10 MPa by default): rigid frictionless walls servo-controlled to it
    consolidate the specimen, then the platens close at `platen_speed` (m/s) while the side walls hold
    it, until the axial stress falls below `stop_fraction` of its peak. The peaks give the
    Mohr-Coulomb envelope (`mohr_coulomb_fit`; None when it cannot be fitted). The servo acts at
    every record: `records` per 1 % of strain. A packed `specimen` of `rock` is loaded instead of
    packing one (then `width`, `height` and `seed` are not used). `progress` shows a status line
    (strain, stress, peak, cracks) as each test loads; `warn` says the result's warnings() as
    RuntimeWarnings (a calibration's trials, which report their own, do not). `threads` sets the worker threads of the packing and the test (None: Simulation's default, one for a
    small specimen; the numbers do not depend on it)."""
    speed, stop_fraction, max_strain = check_loading(platen_speed, stop_fraction, max_strain, records)
    confining = check.confining_stresses(confining)
    warn = check.flag("warn", warn)
    if not confining:
        raise ValueError("confining: give at least one confining stress (Pa)")
    spec = specimen_for(rock, specimen, rectangle_packer(width, height, seed, threads))
    curves = [_biaxial_one(spec, s, speed, stop_fraction, max_strain, records, progress, threads) for s in confining]
    peaks = [float(c.axial_stress.max()) for c in curves]
    try:
        fit = mohr_coulomb_fit(confining, peaks)
    except ValueError:
        fit = None
    result = BiaxialResult(confining_pa=confining, peak_stress_pa=peaks, curves=curves, fit=fit, platen_speed=speed,
                           specimen=spec)
    say(result, warn)
    return result
