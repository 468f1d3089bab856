"""Rock-cutting theory for a wedge (per metre of cutting width), to set a simulated force beside:
Nishimatsu's (1972) and Evans's (1962) formulas. Angles in degrees, stresses in Pa, depth in m,
forces in N/m."""

from __future__ import annotations

import math


def nishimatsu(cohesion: float, friction_angle: float, depth: float, rake_angle: float, tool_friction_angle: float) -> float:
    """Nishimatsu's peak cutting force of a wedge in brittle rock failing in shear:

        F = 2 c d cos(phi) cos(psi - alpha) / ((n + 1) (1 - sin(phi - alpha + psi))),

    with the stress-distribution exponent n = 11.3 - 0.18 alpha (alpha the rake angle in degrees),
    c and phi the rock's Mohr-Coulomb cohesion (Pa) and friction angle, psi the rock-tool
    friction angle and d the cutting depth (m)."""
    phi, alpha, psi = (math.radians(a) for a in (friction_angle, rake_angle, tool_friction_angle))
    n = 11.3 - 0.18 * rake_angle
    return 2 * cohesion * depth * math.cos(phi) * math.cos(psi - alpha) / ((n + 1) * (1 - math.sin(phi - alpha + psi)))


def evans(tensile_strength: float, depth: float, rake_angle: float, tool_friction_angle: float) -> float:
    """Evans's cutting force of a chisel whose chip breaks in tension along a circular arc:

        F = 2 sigma_t d sin(theta) / (1 - sin(theta)),  theta = (90 deg - alpha)/2 + psi,

    with sigma_t the tensile strength (Pa), alpha the rake angle, psi the rock-tool friction angle
    and d the cutting depth (m). It is the upper estimate of the two: the tensile arc it assumes is
    longer than the shear plane of Nishimatsu's."""
    theta = math.radians(0.5 * (90.0 - rake_angle) + tool_friction_angle)
    return 2 * tensile_strength * depth * math.sin(theta) / (1 - math.sin(theta))


def for_cut(macro: dict, depth: float, rake_angle: float, tool_friction: float) -> dict | None:
    """Both formulas for a cut `depth` (m) deep by a wedge of `rake_angle` (degrees) and Coulomb
    `tool_friction` (dimensionless; psi = atan of it) in a rock whose lab values are `macro`
    (smsdem.Rock.macro: cohesion_pa, friction_angle_deg, tensile_strength_pa): N/m, the dry
    rock's; None for a rock without them, or where the tool lies outside either formula (its chip
    angle theta, or phi - alpha + psi, at 90 degrees or more, |psi - alpha| as well, or a rake
    angle past 68.3 degrees, where Nishimatsu's n + 1 = 12.3 - 0.18 alpha reaches 0). The pore
    pressure is in neither formula."""
    keys = ("cohesion_pa", "friction_angle_deg", "tensile_strength_pa")
    if not all(math.isfinite(macro.get(k, math.nan)) for k in keys):
        return None
    c, phi, tensile = (macro[k] for k in keys)
    psi = math.degrees(math.atan(tool_friction))
    theta = 0.5 * (90.0 - rake_angle) + psi
    if max(theta, phi - rake_angle + psi, abs(psi - rake_angle)) >= 90.0 or 12.3 - 0.18 * rake_angle <= 0.0:
        return None
    return {"nishimatsu": nishimatsu(c, phi, depth, rake_angle, psi), "evans": evans(tensile, depth, rake_angle, psi)}
