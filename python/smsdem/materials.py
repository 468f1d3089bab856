"""Contact and bond laws as the user names them (physics.md section 1), validated when built.

Every parameter is in SI units; the docstrings give each unit. Forces are per metre of thickness.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from . import _validate as check


@dataclass(frozen=True)
class LinearContact:
    """Linear contact with Coulomb friction (PFC "linear" model).

    Parameters
    ----------
    modulus : float
        Effective modulus E*, Pa. Normal stiffness kn = A E*/L, with A = 2 min(R_i, R_j) t and
        L = R_i + R_j for two disks (A = 2 R t, L = R against a wall).
    stiffness_ratio : float
        Normal-to-shear stiffness ratio kn/ks, dimensionless.
    friction : float
        Coulomb friction coefficient mu, dimensionless: |Fs| <= mu Fn.
    """

    modulus: float
    stiffness_ratio: float = 1.0
    friction: float = 0.5

    def __post_init__(self):
        object.__setattr__(self, "modulus", check.pascals("contact.modulus", self.modulus))
        object.__setattr__(self, "stiffness_ratio", check.positive("contact.stiffness_ratio", self.stiffness_ratio, "-"))
        object.__setattr__(self, "friction", check.non_negative("contact.friction", self.friction, "-"))


@dataclass(frozen=True)
class ParallelBond:
    """Parallel bond (Potyondy & Cundall 2004, PFC "linearpbond"), in 2D.

    A bond of radius Rb = radius_multiplier * min(R_i, R_j) has area Ab = 2 Rb t and inertia
    Ib = (2/3) Rb^3 t. It breaks in tension when Fn/Ab + moment_factor |M| Rb/Ib reaches
    `tensile_strength`, else in shear when |Fs|/Ab reaches cohesion - sigma_n tan(friction_angle).

    Parameters
    ----------
    modulus : float
        Bond effective modulus Eb*, Pa; normal stiffness per area kbn = Eb*/(R_i + R_j).
    tensile_strength : float
        Tensile strength sigma_c, Pa.
    cohesion : float
        Shear strength at zero normal stress c, Pa.
    stiffness_ratio : float
        kbn/kbs, dimensionless.
    friction_angle : float
        Bond friction angle phi_b, degrees, in [0, 90); 0 gives a constant shear strength.
    radius_multiplier : float
        lambda, dimensionless.
    moment_factor : float
        beta, the weight of the bending moment in the tensile stress, dimensionless.
    """

    modulus: float
    tensile_strength: float
    cohesion: float
    stiffness_ratio: float = 1.0
    friction_angle: float = 0.0
    radius_multiplier: float = 1.0
    moment_factor: float = 1.0

    def __post_init__(self):
        set_ = object.__setattr__
        set_(self, "modulus", check.pascals("bond.modulus", self.modulus))
        set_(self, "tensile_strength", check.pascals("bond.tensile_strength", self.tensile_strength, allow_zero=True))
        set_(self, "cohesion", check.pascals("bond.cohesion", self.cohesion, allow_zero=True))
        set_(self, "stiffness_ratio", check.positive("bond.stiffness_ratio", self.stiffness_ratio, "-"))
        set_(self, "friction_angle", check.in_range("bond.friction_angle", self.friction_angle, 0.0, 90.0, "degrees"))
        set_(self, "radius_multiplier", check.positive("bond.radius_multiplier", self.radius_multiplier, "-"))
        set_(self, "moment_factor", check.non_negative("bond.moment_factor", self.moment_factor, "-"))

    @property
    def tan_friction(self) -> float:
        """tan(friction_angle), dimensionless."""
        return math.tan(math.radians(self.friction_angle))
