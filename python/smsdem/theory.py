"""Rock-cutting theory for a wedge (per metre of cutting width), to set a simulated force beside:
Nishimatsu's (1972) and Evans's (1962) formulas. Angles in degrees, stresses in Pa, depth in m,
forces in N/m."""

from __future__ import annotations

import math


def stress_exponent(rake_angle: float) -> float:
    """Nishimatsu's stress-distribution exponent n = 11.3 - 0.18 alpha (the rake angle alpha in
    degrees); his formula holds while n + 1 > 0, a rake under 68.3 degrees."""
    return 11.3 - 0.18 * rake_angle


def chip_angle(rake_angle: float, tool_friction_angle: float) -> float:
    """Evans's chip angle theta = (90 - alpha) / 2 + psi, degrees (alpha the rake angle, psi the
    rock-tool friction angle, degrees); his formula holds while theta < 90."""
    return 0.5 * (90.0 - rake_angle) + tool_friction_angle


def friction_angle_of(tool_friction: float) -> float:
    """The rock-tool friction angle psi = atan(mu), degrees, of a Coulomb friction mu (dimensionless)."""
    return math.degrees(math.atan(tool_friction))


def nishimatsu(cohesion: float, friction_angle: float, depth: float, rake_angle: float, tool_friction_angle: float) -> float:
    """Nishimatsu's peak cutting force of a wedge in brittle rock failing in shear:

        F = 2 c d cos(phi) cos(psi - alpha) / ((n + 1) (1 - sin(phi - alpha + psi))),

    with the stress-distribution exponent n = 11.3 - 0.18 alpha (alpha the rake angle in degrees),
    c and phi the rock's Mohr-Coulomb cohesion (Pa) and friction angle, psi the rock-tool
    friction angle and d the cutting depth (m)."""
    phi, alpha, psi = (math.radians(a) for a in (friction_angle, rake_angle, tool_friction_angle))
    n = stress_exponent(rake_angle)
    return 2 * cohesion * depth * math.cos(phi) * math.cos(psi - alpha) / ((n + 1) * (1 - math.sin(phi - alpha + psi)))


def evans(tensile_strength: float, depth: float, rake_angle: float, tool_friction_angle: float) -> float:
    """Evans's cutting force of a chisel whose chip breaks in tension along a circular arc:

        F = 2 sigma_t d sin(theta) / (1 - sin(theta)),  theta = (90 deg - alpha)/2 + psi,

    with sigma_t the tensile strength (Pa), alpha the rake angle, psi the rock-tool friction angle
    and d the cutting depth (m). It is the upper estimate of the two: the tensile arc it assumes is
    longer than the shear plane of Nishimatsu's."""
    theta = math.radians(chip_angle(rake_angle, tool_friction_angle))
    return 2 * tensile_strength * depth * math.sin(theta) / (1 - math.sin(theta))


#: The lab values (Rock.macro keys) each formula takes.
TAKES = {"nishimatsu": ("cohesion_pa", "friction_angle_deg"), "evans": ("tensile_strength_pa",)}


def left_out(macro: dict, rake_angle: float, tool_friction: float) -> dict[str, str]:
    """Why `for_cut` leaves a formula out, for each it leaves out: the rock's lab values `macro`
    lack what it takes (TAKES), or the tool lies outside it (Evans's chip angle theta = (90 -
    alpha) / 2 + psi at 90 degrees or more; for Nishimatsu's, phi - alpha + psi or |psi - alpha| at
    90 or more, or a rake angle past 68.3 degrees, where its n + 1 = 12.3 - 0.18 alpha reaches 0).
    Angles in degrees, `tool_friction` dimensionless (psi = atan of it)."""
    psi = friction_angle_of(tool_friction)
    why = {}
    for name, keys in TAKES.items():
        lacking = [k for k in keys if not math.isfinite(macro.get(k, math.nan))]
        if lacking:
            why[name] = f"the rock's lab values (Rock.macro) hold no {' or '.join(lacking)}"
        elif name == "evans" and chip_angle(rake_angle, psi) >= 90.0:
            why[name] = "the tool lies outside it (its chip angle (90 - rake) / 2 + atan(mu) at 90 degrees or more)"
        elif name == "nishimatsu" and (max(macro["friction_angle_deg"] - rake_angle + psi, abs(psi - rake_angle)) >= 90.0
                                       or stress_exponent(rake_angle) + 1 <= 0.0):
            why[name] = "the tool lies outside it (phi - rake + atan(mu) or |atan(mu) - rake| at 90 degrees or more, or a rake past 68.3)"
    return why


def for_cut(macro: dict, depth: float, rake_angle: float, tool_friction: float) -> dict | None:
    """The formulas for a cut `depth` (m) deep by a wedge of `rake_angle` (degrees) and Coulomb
    `tool_friction` (dimensionless; psi = atan of it) in a rock whose lab values are `macro`
    (smsdem.Rock.macro), N/m, the dry rock's: Nishimatsu's where it holds cohesion_pa and
    friction_angle_deg, Evans's where it holds tensile_strength_pa, each where the tool lies
    inside it (`left_out` says why one is not). None where neither is left. The pore pressure is
    in neither."""
    why = left_out(macro, rake_angle, tool_friction)
    psi = friction_angle_of(tool_friction)
    out = {}
    if "nishimatsu" not in why:
        out["nishimatsu"] = nishimatsu(macro["cohesion_pa"], macro["friction_angle_deg"], depth, rake_angle, psi)
    if "evans" not in why:
        out["evans"] = evans(macro["tensile_strength_pa"], depth, rake_angle, psi)
    return out or None
