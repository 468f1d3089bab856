"""The strength laws that turn lab measurements into a rock's strengths (physics.md section 3; the
paper's Eq. 1-2 and the Mohr-Coulomb envelope): small pure functions, SI units."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from . import _validate as check


def compressive_strength(force: float, area: float) -> float:
    """The paper's Eq. 1: R = P / A, Pa, from the peak load `force` (N) on the cross-section `area` (m^2)."""
    return check.non_negative("force", force, "N") / check.positive("area", area, "m^2")


def brazilian_tensile_strength(force: float, diameter: float, thickness: float = 1.0) -> float:
    """The paper's Eq. 2: sigma_t = 2 P / (pi d t), Pa, from the peak load `force` (N) on a disk of
    `diameter` (m) and `thickness` (m; 1 for a 2D force per metre)."""
    force = check.non_negative("force", force, "N")
    return 2.0 * force / (math.pi * check.positive("diameter", diameter, "m") * check.positive("thickness", thickness, "m"))


@dataclass(frozen=True)
class MohrCoulomb:
    """A Mohr-Coulomb envelope sigma1 = ucs + slope * sigma3."""

    cohesion_pa: float
    friction_angle_deg: float
    ucs_pa: float
    slope: float


def mohr_coulomb_cohesion(sigma_c: float, friction_angle_deg: float) -> float:
    """c = sigma_c (1 - sin phi) / (2 cos phi), Pa: the cohesion of the Mohr-Coulomb line through a
    uniaxial strength sigma_c (Pa) with friction angle phi (degrees)."""
    phi = math.radians(friction_angle_deg)
    return sigma_c * (1.0 - math.sin(phi)) / (2.0 * math.cos(phi))


def mohr_coulomb_fit(sigma3, sigma1) -> MohrCoulomb:
    """Least-squares fit of sigma1 = sigma_c + q sigma3 to triaxial (or biaxial) peaks, Pa; then
    phi = asin((q - 1)/(q + 1)) and c = sigma_c (1 - sin phi) / (2 cos phi) (physics.md section 3)."""
    s3 = np.asarray(sigma3, dtype=float)
    s1 = np.asarray(sigma1, dtype=float)
    if s3.shape != s1.shape or s3.ndim != 1 or len(s3) < 2 or len(np.unique(s3)) < 2:
        raise ValueError("sigma3, sigma1: need at least two tests at different confining stresses, one peak each (Pa)")
    if not (np.isfinite(s3).all() and np.isfinite(s1).all()):
        raise ValueError("sigma3, sigma1: every stress must be a finite number (Pa)")
    q, ucs = (float(v) for v in np.polyfit(s3, s1, 1))  # Python floats: a summary prints and writes them
    if q <= 1.0:
        raise ValueError(f"sigma1: the peaks rise with confinement at a slope of {q:.3f} <= 1: no friction angle fits")
    phi = math.degrees(math.asin((q - 1.0) / (q + 1.0)))
    return MohrCoulomb(mohr_coulomb_cohesion(ucs, phi), phi, ucs, q)
