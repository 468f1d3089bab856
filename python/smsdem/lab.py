"""Lab tests, real and virtual (physics.md section 3; the paper's Sec. 2.2 and 3.1).

The paper's Eq. 1-2 and the Mohr-Coulomb fit (in `strength`) turn lab measurements into strengths;
the virtual tests load bonded specimens as a rock lab does: uniaxial compression between rigid platens (UCS,
Young's modulus, Poisson's ratio), biaxial compression with servo-controlled confining walls
(peaks, Mohr-Coulomb envelope), and the Brazilian disk between the ISRM's curved jaws (tensile
strength).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from . import _validate as check
from . import gauges
from .jaws import add_jaws, box_centre
from .io import json_ready
from .lab_biaxial import BiaxialCurve, BiaxialResult, biaxial  # noqa: F401 (smsdem.lab holds all three tests)
from .lab_files import SavedToFolder
from .lab_loading import (UNFAILED, what_ran, check_loading, load_to_failure, packing_extent, platens,
                          rectangle_packer, say, size_warning, specimen_for, specimen_size, still_at_peak)
from .materials import Rock
from .specimen import LAB_DAMPING, Specimen
from .strength import brazilian_tensile_strength


@dataclass(frozen=True, eq=False)  # arrays: `==` is identity
class CompressionResult(SavedToFolder):
    """A virtual uniaxial compression test: the curves (one entry per record) and what they give.

    axial_strain (shortening positive, from the platens' closure), gauge_strain (the shortening
    between two bands of particles at a quarter and three quarters of the height, as an
    extensometer on the specimen reads it), lateral_strain (widening positive, of the particles in
    the middle half of the height, `gauges.lateral_strain`), axial_stress (Pa),
    cracks_tensile, cracks_shear (cumulative counts); ucs_pa (the peak stress), young_modulus_pa
    (secant at half the peak, from the platens' closure, on which the presets are
    calibrated), poisson_ratio (lateral over axial strain there); young_modulus_gauge_pa and
    poisson_ratio_gauge, the same from the gauge strain: the rock itself, without the compliance of
    the platens' contacts and the specimen's ends (docs/decisions.md); platen_speed (m/s, the
    closing speed of the two platens together); cracks, the crack log (Simulation.cracks);
    positions_at_end, the particles' centres when the test stopped, (n, 2) m, and time_at_end, its
    simulated time then, s; failed, whether it
    stopped at the specimen's failure, not at its max_strain (where still at its peak, ucs_pa is a
    lower bound of the strength).
    """

    axial_strain: np.ndarray = field(repr=False)  # its repr: the numbers, not the curves
    gauge_strain: np.ndarray = field(repr=False)
    lateral_strain: np.ndarray = field(repr=False)
    axial_stress: np.ndarray = field(repr=False)
    cracks_tensile: np.ndarray = field(repr=False)
    cracks_shear: np.ndarray = field(repr=False)
    ucs_pa: float
    young_modulus_pa: float
    poisson_ratio: float
    young_modulus_gauge_pa: float
    poisson_ratio_gauge: float
    platen_speed: float
    specimen: Specimen = field(repr=False)
    cracks: np.ndarray = field(repr=False)
    positions_at_end: np.ndarray | None = field(default=None, repr=False)
    time_at_end: float | None = field(default=None, repr=False)
    failed: bool = True

    @property
    def strength_is_lower_bound(self) -> bool:
        """Whether ucs_pa is a lower bound of the strength: the test stopped at its max_strain
        still at its peak stress (lab_loading.still_at_peak)."""
        return still_at_peak(self.failed, self.axial_stress)

    def warnings(self) -> list[str]:
        """Where the values are not the rock's: the specimen was still at its peak stress when the
        test stopped at its max_strain, is few grains across (lab_loading.size_warning), or had
        cracked by half the peak, where E and nu are read (a stiff rock's locked-in stress, or
        weak bonds), or a Poisson's ratio lies outside the (-1, 1) of an elastic 2D solid."""
        told = ([UNFAILED.format(what="the specimen", strength="ucs_pa is the largest stress it held")]
                if self.strength_is_lower_bound else [])
        if (small := size_warning(self.specimen)) is not None:
            told.append(small)
        half, bonds = _half_peak(self.axial_stress), len(self.specimen.bond_pairs)
        broken = int(self.cracks_tensile[half] + self.cracks_shear[half])
        if bonds and broken > CRACKED_BY_HALF_PEAK * bonds:
            told.append(f"{broken} of the specimen's {bonds} bonds ({100 * broken / bonds:.0f} %) had broken by half the "
                        "peak, where E and nu are read: they are a cracking specimen's, not the rock's elastic values")
        for name in ("poisson_ratio", "poisson_ratio_gauge"):
            nu = getattr(self, name)
            if np.isfinite(nu) and not -1.0 < nu < 1.0:  # (not finite: no strain to read it by, None in the summary)
                told.append(f"{name} {nu:.3g} is outside (-1, 1), where an elastic 2D solid's lies: the specimen "
                            "was widening as it cracked")
        return told

    def summary(self) -> dict:
        """The derived values, as `smsdem lab ucs` writes them to summary.json."""
        return json_ready({
            "test": "uniaxial compression",
            **what_ran(self.specimen),
            **packing_extent(self.specimen),
            "platen_speed_m_per_s": self.platen_speed,
            "ucs_pa": self.ucs_pa,
            "young_modulus_pa": self.young_modulus_pa,
            "poisson_ratio": self.poisson_ratio,
            "young_modulus_gauge_pa": self.young_modulus_gauge_pa,
            "poisson_ratio_gauge": self.poisson_ratio_gauge,
            "cracks_tensile": int(self.cracks_tensile[-1]) if len(self.cracks_tensile) else 0,
            "cracks_shear": int(self.cracks_shear[-1]) if len(self.cracks_shear) else 0,
            "specimen_failed": bool(self.failed),  # past its peak; else it stopped at its max_strain
            "warnings": self.warnings(),
        })


#: More than this fraction of the bonds broken by half the peak, the secant E and nu read there
#: are a cracking specimen's (the presets' paper-size specimens have 2-3 % broken there).
CRACKED_BY_HALF_PEAK = 0.1


def _half_peak(stress: np.ndarray) -> int:
    """The first record at half the peak stress, where the secant E and nu are read."""
    return int(np.argmax(stress >= 0.5 * stress.max()))


def uniaxial_compression(
    rock: Rock,
    *,
    width: float = 0.025,
    height: float = 0.05,
    seed: int = 0,
    platen_speed: float = 0.025,
    stop_fraction: float = 0.7,
    max_strain: float = 0.03,
    records: int = 400,
    specimen: Specimen | None = None,
    progress: bool = False,
    warn: bool = True,
    threads: int | None = None,
) -> CompressionResult:
    """Compress a `width` x `height` (m, each at most 1) specimen of `rock` between two rigid frictionless platens
    closing at `platen_speed` (m/s, both together, at most MAX_PLATEN_SPEED; at the default, halving
    it moves BLACK's UCS by 0.1 %, benchmarks/rates.py) until the stress falls below `stop_fraction` of
    its peak or the strain reaches `max_strain`. The paper's specimen is 25 x 50 mm (the default).
    `records` sets the expected number of curve points up to a strain of 1 %. A packed `specimen`
    of `rock` is loaded instead of packing one (then `width`, `height` and `seed` are not used).
    `progress` shows a status line (strain, stress, peak, cracks) as it loads; `warn` says the
    result's warnings() as RuntimeWarnings (a calibration's trials, which read E alone, do not).
    `threads` sets the worker threads of the packing and the test (None: Simulation's default, one for a
    small specimen; the numbers do not depend on it)."""
    speed, stop_fraction, max_strain = check_loading(platen_speed, stop_fraction, max_strain, records)
    warn = check.flag("warn", warn)
    spec = specimen_for(rock, specimen, rectangle_packer(width, height, seed, threads))
    x0, r = spec.positions, spec.radii
    sim = spec.simulation(damping=LAB_DAMPING, threads=threads)
    bottom, top, gap0 = platens(sim, x0, r, speed)
    y_mid, band = (x0[:, 1] - r).min() + 0.5 * gap0, 0.25 * gap0
    w0 = gauges.width_at_mid_height(x0, r, y_mid, band)
    gauge = gauges.gauge_bands(x0, y_mid, 0.25 * gap0, spec.rock.r_max)
    middle = np.flatnonzero(np.abs(x0[:, 1] - y_mid) < band)

    def measure():
        strain = (bottom.displacement[1] - top.displacement[1]) / gap0
        stress = 0.5 * (top.force[1] - bottom.force[1]) / w0
        x = sim.positions
        return strain, stress, (gauges.lateral_strain(x, x0, middle), gauges.gauge_strain(x, x0, gauge))

    chunk = max(1, round(0.01 * gap0 / speed / records / sim.dt))
    (strain, stress, extra, tensile, shear), failed = load_to_failure(sim, chunk, measure, stop_fraction, max_strain,
                                                                      progress)
    lateral, gauged = extra.T
    peak, half = float(stress.max()), _half_peak(stress)
    result = CompressionResult(
        axial_strain=strain,
        gauge_strain=gauged,
        lateral_strain=lateral,
        axial_stress=stress,
        cracks_tensile=tensile,
        cracks_shear=shear,
        ucs_pa=peak,
        young_modulus_pa=float(stress[half] / strain[half]),
        poisson_ratio=float(lateral[half] / strain[half]),
        young_modulus_gauge_pa=float(stress[half] / gauged[half]),
        poisson_ratio_gauge=float(lateral[half] / gauged[half]),
        platen_speed=speed,
        specimen=spec,
        cracks=sim.cracks,
        positions_at_end=sim.positions,
        time_at_end=sim.time,
        failed=failed,
    )
    say(result, warn)
    return result


@dataclass(frozen=True, eq=False)  # arrays: `==` is identity
class BrazilianResult(SavedToFolder):
    """A virtual Brazilian test: jaw closure (m) and force (N per metre of thickness) per record,
    cumulative cracks, and the tensile strength 2 F_peak / (pi D t), Pa; jaw_ratio is the jaws'
    radius over the disk's (None: flat platens); cracks, the crack log (Simulation.cracks);
    positions_at_end, the particles' centres when the test stopped, (n, 2) m, and time_at_end, its
    simulated time then, s; failed, whether the disk split before the jaws closed by max_strain of
    its diameter (else the strength is a lower bound). diameter is the gap between the jaws' contacts as packed, m: the disk's extent, within
    a grain of the diameter asked for, and the D of the tensile strength."""

    closure: np.ndarray = field(repr=False)  # its repr: the numbers, not the curves
    force: np.ndarray = field(repr=False)
    cracks_tensile: np.ndarray = field(repr=False)
    cracks_shear: np.ndarray = field(repr=False)
    tensile_strength_pa: float
    platen_speed: float
    diameter: float
    jaw_ratio: float | None
    specimen: Specimen = field(repr=False)
    cracks: np.ndarray = field(repr=False)
    positions_at_end: np.ndarray | None = field(default=None, repr=False)
    time_at_end: float | None = field(default=None, repr=False)
    failed: bool = True

    @property
    def strength_is_lower_bound(self) -> bool:
        """Whether tensile_strength_pa is a lower bound: the disk had not split when the test stopped,
        whatever its load did (a drop before the split is the disk seating under the jaws, which
        the loading goes on past; lab_loading.load_to_failure)."""
        return not self.failed

    def warnings(self) -> list[str]:
        """Where the tensile strength is not the rock's: the disk had not split when the test stopped."""
        return [] if self.failed else [UNFAILED.format(what="the disk", strength="the tensile strength is of the "
                                                                                  "largest force it held")]

    def summary(self) -> dict:
        """The derived values, as `smsdem lab brazilian` writes them to summary.json."""
        return json_ready({
            "test": "Brazilian",
            **what_ran(self.specimen),
            "diameter_m": self.diameter,
            "seed": self.specimen.seed,
            "platen_speed_m_per_s": self.platen_speed,
            "jaw_ratio": self.jaw_ratio,
            "peak_force_n_per_m": float(self.force.max()),
            "tensile_strength_pa": self.tensile_strength_pa,
            "cracks_tensile": int(self.cracks_tensile[-1]),
            "cracks_shear": int(self.cracks_shear[-1]),
            "specimen_failed": bool(self.failed),  # past its peak; else it stopped at its max_strain
            "warnings": self.warnings(),
        })


def brazilian(
    rock: Rock,
    *,
    diameter: float = 0.025,
    seed: int = 0,
    platen_speed: float = 0.025,
    jaw_ratio: float | None = 1.5,
    stop_fraction: float = 0.5,
    max_strain: float = 0.05,
    records: int = 400,
    specimen: Specimen | None = None,
    progress: bool = False,
    warn: bool = True,
    threads: int | None = None,
) -> BrazilianResult:
    """Split a disk of `diameter` (m, at most 1; the paper's 25 mm by default) of `rock` between the ISRM's
    curved jaws, of `jaw_ratio` times the disk's radius (dimensionless; 1.5, ISRM 1978) and
    frictionless, closing at `platen_speed` (m/s, both together; at the default, halving it moves
    BLACK's tensile strength, the mean over packings 0-2, by 0.7 %, and one disk's by up to 36 %:
    where the split runs is chaotic), until the disk splits: the force falls
    below `stop_fraction` of its peak with bonds broken since the peak within a quarter of the
    diameter of the centre, where the split begins. A drop with bonds broken only nearer the jaws
    is a jaw seating on a grain; the load climbs again, to 3.6 times it for BLACK's packing 0
    (benchmarks/RESULTS.md, "A seating drop is not the split"). The test also stops when the
    closure reaches `max_strain` of the diameter.

    `jaw_ratio=None` loads between flat frictionless platens instead, as PFC's own test does. Each
    platen then meets one particle, which can slide out sideways or let the disk turn, so the load
    falls before the disk splits: a third to a half below the jaws' value for BLACK
    (benchmarks/RESULTS.md, "The Brazilian test between curved jaws"). The tensile strength is
    the paper's Eq. 2 with the peak force per metre, 2 F / (pi D). A packed `specimen` of `rock`
    is split instead of packing one (then `diameter` and `seed` are not used). `progress` shows a
    status line (the closure over the diameter, force, peak, cracks) as it loads; `warn` says the
    result's warnings() as RuntimeWarnings. `threads` sets the worker threads of the packing and the test (None: Simulation's default, one for a
    small specimen; the numbers do not depend on it)."""
    speed, stop_fraction, max_strain = check_loading(platen_speed, stop_fraction, max_strain, records)
    warn = check.flag("warn", warn)
    jaw_ratio = None if jaw_ratio is None else check.positive("jaw_ratio", jaw_ratio, "-")
    if jaw_ratio is not None and not jaw_ratio > 1.0:
        raise ValueError(f"jaw_ratio: the jaws must be wider than the disk, a radius ratio > 1, got {jaw_ratio}")
    spec = specimen_for(rock, specimen,
                        lambda rock: Specimen.disk(specimen_size("diameter", diameter), rock, seed=seed, threads=threads))
    sim = spec.simulation(damping=LAB_DAMPING, threads=threads)
    x, r = spec.positions, spec.radii
    bottom, top, gap0 = platens(sim, x, r, speed) if jaw_ratio is None else add_jaws(sim, x, r, speed, jaw_ratio)

    def measure():
        closure = bottom.displacement[1] - top.displacement[1]
        return closure / gap0, 0.5 * (top.force[1] - bottom.force[1]), closure

    chunk = max(1, round(0.01 * gap0 / speed / records / sim.dt))
    centre = box_centre(x, r)

    def split(cracks) -> bool:
        return bool((np.hypot(cracks["x"] - centre[0], cracks["y"] - centre[1]) < 0.25 * gap0).any())

    (_, force, closure, tensile, shear), failed = load_to_failure(sim, chunk, measure, stop_fraction, max_strain, progress,
                                                                  split, "N/m", "closure/gap")
    result = BrazilianResult(
        closure=closure,
        force=force,
        cracks_tensile=tensile,
        cracks_shear=shear,
        tensile_strength_pa=brazilian_tensile_strength(float(force.max()), float(gap0)),
        platen_speed=speed,
        diameter=float(gap0),
        jaw_ratio=jaw_ratio,
        specimen=spec,
        cracks=sim.cracks,
        positions_at_end=sim.positions,
        time_at_end=sim.time,
        failed=failed,
    )
    say(result, warn)
    return result
