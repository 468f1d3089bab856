"""Lab tests, real and virtual (physics.md section 3; the paper's Sec. 2.2 and 3.1).

The paper's Eq. 1-2 and the Mohr-Coulomb fit turn lab measurements into strengths; the virtual
uniaxial compression test measures a bonded specimen's UCS, Young's modulus and Poisson's ratio.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from . import _validate as check
from .materials import Rock
from .specimen import Specimen


def compressive_strength(force: float, area: float) -> float:
    """The paper's Eq. 1: R = P / A, Pa, from the peak load `force` (N) on the cross-section `area` (m^2)."""
    return check.non_negative("force", force, "N") / check.positive("area", area, "m^2")


def brazilian_tensile_strength(force: float, diameter: float, thickness: float = 1.0) -> float:
    """The paper's Eq. 2: sigma_t = 2 P / (pi d t), Pa, from the peak load `force` (N) on a disk of
    `diameter` (m) and `thickness` (m; 1 for a 2D force per metre)."""
    check.non_negative("force", force, "N")
    return 2.0 * force / (math.pi * check.positive("diameter", diameter, "m") * check.positive("thickness", thickness, "m"))


@dataclass(frozen=True)
class MohrCoulomb:
    """A Mohr-Coulomb envelope sigma1 = ucs + slope * sigma3."""

    cohesion_pa: float
    friction_angle_deg: float
    ucs_pa: float
    slope: float


def mohr_coulomb_fit(sigma3, sigma1) -> MohrCoulomb:
    """Least-squares fit of sigma1 = sigma_c + q sigma3 to triaxial (or biaxial) peaks, Pa; then
    phi = asin((q - 1)/(q + 1)) and c = sigma_c (1 - sin phi) / (2 cos phi) (physics.md section 3)."""
    s3 = np.asarray(sigma3, dtype=float)
    s1 = np.asarray(sigma1, dtype=float)
    if s3.shape != s1.shape or s3.ndim != 1 or len(s3) < 2 or len(np.unique(s3)) < 2:
        raise ValueError("sigma3, sigma1: need at least two tests at different confining stresses, one peak each (Pa)")
    if not (np.isfinite(s3).all() and np.isfinite(s1).all()):
        raise ValueError("sigma3, sigma1: every stress must be a finite number (Pa)")
    q, ucs = np.polyfit(s3, s1, 1)
    if q <= 1.0:
        raise ValueError(f"sigma1: the peaks rise with confinement at a slope of {q:.3f} <= 1: no friction angle fits")
    phi = math.asin((q - 1.0) / (q + 1.0))
    return MohrCoulomb(ucs * (1.0 - math.sin(phi)) / (2.0 * math.cos(phi)), math.degrees(phi), float(ucs), float(q))


@dataclass(frozen=True)
class CompressionResult:
    """A virtual uniaxial compression test: the curves (one entry per record) and what they give.

    axial_strain (shortening positive), lateral_strain (widening positive), axial_stress (Pa),
    cracks_tensile, cracks_shear (cumulative counts); ucs_pa (the peak stress), young_modulus_pa
    (secant at half the peak), poisson_ratio (lateral over axial strain there), platen_speed (m/s, the
    closing speed of the two platens together).
    """

    axial_strain: np.ndarray
    lateral_strain: np.ndarray
    axial_stress: np.ndarray
    cracks_tensile: np.ndarray
    cracks_shear: np.ndarray
    ucs_pa: float
    young_modulus_pa: float
    poisson_ratio: float
    platen_speed: float
    specimen: Specimen = field(repr=False)

    def summary(self) -> dict:
        """The derived values, as `smsdem lab ucs` writes them to summary.json."""
        return {
            "test": "uniaxial compression",
            "rock": self.specimen.rock.name,
            "particles": len(self.specimen),
            "porosity": self.specimen.porosity,
            "platen_speed_m_per_s": self.platen_speed,
            "ucs_pa": self.ucs_pa,
            "young_modulus_pa": self.young_modulus_pa,
            "poisson_ratio": self.poisson_ratio,
            "cracks_tensile": int(self.cracks_tensile[-1]) if len(self.cracks_tensile) else 0,
            "cracks_shear": int(self.cracks_shear[-1]) if len(self.cracks_shear) else 0,
        }


def _width_at_mid_height(x: np.ndarray, r: np.ndarray, y_mid: float, band: float) -> float:
    """Width of the specimen in the band |y - y_mid| < band: between the mean outer edges of the
    three outermost particles on each side, m."""
    inside = np.abs(x[:, 1] - y_mid) < band
    left = np.sort(x[inside, 0] - r[inside])[:3].mean()
    right = np.sort(x[inside, 0] + r[inside])[-3:].mean()
    return right - left


def uniaxial_compression(
    rock: Rock,
    *,
    width: float = 0.025,
    height: float = 0.05,
    seed: int = 0,
    platen_speed: float = 0.05,
    stop_fraction: float = 0.7,
    max_strain: float = 0.03,
    records: int = 400,
    specimen: Specimen | None = None,
    progress: bool = False,
) -> CompressionResult:
    """Compress a `width` x `height` (m) specimen of `rock` between two rigid frictionless platens
    closing at `platen_speed` (m/s, both together) until the stress falls below `stop_fraction` of
    its peak or the strain reaches `max_strain`. The paper's specimen is 25 x 50 mm (the default).
    `records` sets the expected number of curve points up to a strain of 1 %."""
    speed = check.positive("platen_speed", platen_speed, "m/s")
    check.in_range("stop_fraction", stop_fraction, 0.0, 1.0, "-")
    check.positive("max_strain", max_strain, "-")
    spec = specimen or Specimen.rectangle(width, height, rock, seed=seed)
    x0, r = spec.positions, spec.radii
    sim = spec.simulation(damping=0.7)
    bottom_y, top_y = (x0[:, 1] - r).min(), (x0[:, 1] + r).max()
    left, right = x0[:, 0].min() - width, x0[:, 0].max() + width
    bottom = sim.add_wall([[left, bottom_y], [right, bottom_y]], velocity=(0.0, 0.5 * speed), friction=0.0)
    top = sim.add_wall([[left, top_y], [right, top_y]], velocity=(0.0, -0.5 * speed), friction=0.0)
    gap0 = top_y - bottom_y
    y_mid, band = 0.5 * (bottom_y + top_y), 0.25 * gap0
    w0 = _width_at_mid_height(x0, r, y_mid, band)
    chunk = max(1, round(0.01 * gap0 / speed / records / sim.dt))
    strain, lateral, stress, tensile, shear = [], [], [], [], []
    peak = 0.0
    while True:
        sim.step(chunk)
        closed = bottom.displacement[1] - top.displacement[1]
        s = 0.5 * (top.force[1] - bottom.force[1]) / w0
        strain.append(closed / gap0)
        stress.append(s)
        lateral.append(_width_at_mid_height(sim.positions, r, y_mid, band) / w0 - 1.0)
        modes = sim.cracks["mode"]
        tensile.append(int((modes == "tensile").sum()))
        shear.append(int((modes == "shear").sum()))
        peak = max(peak, s)
        if progress:
            print(f"\rstrain {strain[-1]:.2e}  stress {s / 1e6:8.3f} MPa  peak {peak / 1e6:8.3f} MPa  cracks {tensile[-1] + shear[-1]}", end="")
        if (peak > 0 and s < stop_fraction * peak) or strain[-1] >= max_strain:
            break
    if progress:
        print()
    strain, lateral, stress = np.array(strain), np.array(lateral), np.array(stress)
    half = int(np.argmax(stress >= 0.5 * peak))
    return CompressionResult(
        axial_strain=strain,
        lateral_strain=lateral,
        axial_stress=stress,
        cracks_tensile=np.array(tensile),
        cracks_shear=np.array(shear),
        ucs_pa=float(peak),
        young_modulus_pa=float(stress[half] / strain[half]),
        poisson_ratio=float(lateral[half] / strain[half]),
        platen_speed=speed,
        specimen=spec,
    )
