"""The pore water and its smoothed-particle solver's settings (physics.md section 2), validated when
built; SI units, each given in the docstrings.
"""

from __future__ import annotations

from dataclasses import dataclass

from . import _validate as check
from . import _core

_BOUNDARY_DEFAULT_THRESHOLD = {"divergence": 1.5, "count": 0.75}

#: Gauge pressure at which the pore water cavitates, Pa (-0.099 MPa: the vapour pressure less the
#: atmosphere's): the floor of a fluid with `cavitation`, however high the ambient pressure.
CAVITATION_PRESSURE: float = _core.CAVITATION_PRESSURE


@dataclass(frozen=True)
class PoreFluid:
    """Pore water and its smoothed-particle solver (physics.md section 2; the paper's Sec. 3.2-3.3).

    The pressure obeys dp/dt = D lap(p) - biot_coefficient * biot_modulus * d(eps_v)/dt with
    D = biot_modulus * permeability / viscosity, on the particle centres.

    Parameters
    ----------
    biot_modulus : float
        Biot modulus M, Pa.
    permeability : float
        Intrinsic permeability k, m^2 (0 = undrained). The diffusion is explicit: where one step
        per fluid update would use more than half of its stability limit (for the presets' grains
        at the cutting case's step, k above about 9e-13), a Simulation integrates each update in
        as many equal steps as keep each within it (Simulation.diffusion_substeps; the fluid's
        cost grows with them), and refuses a k that would need more than 1,000. Above 1e-7 m^2,
        no rock's, k is refused here (almost surely millidarcy given as m^2).
    viscosity : float
        Dynamic viscosity of the water mu, Pa s.
    biot_coefficient : float
        Biot coefficient alpha_B, dimensionless.
    smoothing_length : float
        Kernel smoothing length h, m (Wendland C2, support 2h); the paper's 1.4 mm.
    cavitation : bool
        Clamp the pressure at the vapour pressure (CAVITATION_PRESSURE, -0.099 MPa gauge).
    boundary : str
        Free-surface rule: "divergence" (position divergence below `boundary_threshold`, 1.5 by
        default) or "count" (fewer than `boundary_threshold`, 0.75 by default, times the typical
        number of kernel neighbours: the paper's rule).
    diffusion : str
        "consistent" (the Laplacian, renormalised to be exact for a quadratic) or "paper" (Eq. 11,
        which is half of it, with the consistent form's 0.01 h^2 softening: about 1 %).
    boundary_threshold : float, optional
        See `boundary`; dimensionless.
    interval : int
        DEM steps per fluid update (1 = every step; more sub-cycles the fluid, using the mean
        velocities over the interval, and holds its force that long, which feeds moving particles
        energy: a Simulation with free particles warns of it).
    boundary_force : bool
        Free-surface particles feel the pressure-gradient force too (default), so the water outside
        confines the surface; False is the paper's rule (no coupling force on them), under which
        a suction inside spalls every new crack face.
    crack_drainage : bool
        Cracks that reach the free surface fill with the water outside: every grain of a network
        of broken bonds (bonds sharing a grain) with one grain on the free surface is held at the
        ambient pressure, from the fluid update after it reaches the surface; a network sealed
        inside keeps its pore pressure. False (the default) is the free-surface rule alone, which
        sees almost no crack (a bond's crack opens by a fraction of a grain), so a cracked cut
        zone stays undrained. On the paper's block at its k, drainage takes the pressure effect
        away (the paper's rise lies between the two; benchmarks/RESULTS.md, "Cracks open to the
        sea, in the solver").
    """

    biot_modulus: float = 2e9
    permeability: float = 1e-15
    viscosity: float = 1e-3
    biot_coefficient: float = 1.0
    smoothing_length: float = 1.4e-3
    cavitation: bool = True
    boundary: str = "divergence"
    diffusion: str = "consistent"
    boundary_threshold: float | None = None
    interval: int = 1
    boundary_force: bool = True
    crack_drainage: bool = False

    def __post_init__(self):
        set_ = object.__setattr__
        set_(self, "biot_modulus", check.pascals("fluid.biot_modulus", self.biot_modulus))
        set_(self, "permeability", check.permeability("fluid.permeability", self.permeability))
        set_(self, "viscosity", check.positive("fluid.viscosity", self.viscosity, "Pa s"))
        set_(self, "biot_coefficient", check.in_range("fluid.biot_coefficient", self.biot_coefficient, 0.0, 1.0, "-", hi_open=False))
        set_(self, "smoothing_length", check.positive("fluid.smoothing_length", self.smoothing_length, "m"))
        if not isinstance(self.boundary, str) or self.boundary not in _BOUNDARY_DEFAULT_THRESHOLD:
            raise ValueError(f'fluid.boundary: "divergence" or "count", got {self.boundary!r}')
        if self.diffusion not in ("consistent", "paper"):
            raise ValueError(f'fluid.diffusion: "consistent" or "paper", got {self.diffusion!r}')
        threshold = _BOUNDARY_DEFAULT_THRESHOLD[self.boundary] if self.boundary_threshold is None else self.boundary_threshold
        set_(self, "boundary_threshold", check.positive("fluid.boundary_threshold", threshold, "-"))
        set_(self, "interval", check.whole("fluid.interval", self.interval, what=" of DEM steps"))
        set_(self, "cavitation", check.flag("fluid.cavitation", self.cavitation))
        set_(self, "boundary_force", check.flag("fluid.boundary_force", self.boundary_force))
        set_(self, "crack_drainage", check.flag("fluid.crack_drainage", self.crack_drainage))

    @property
    def diffusivity(self) -> float:
        """Pressure diffusivity D = M k / mu, m^2/s."""
        return self.biot_modulus * self.permeability / self.viscosity

    def description(self) -> dict:
        """The fluid as a run's summary states it: SI keys with their units."""
        return {"biot_modulus_pa": self.biot_modulus, "permeability_m2": self.permeability,
                "viscosity_pa_s": self.viscosity, "diffusivity_m2_per_s": self.diffusivity,
                "biot_coefficient": self.biot_coefficient, "smoothing_length_m": self.smoothing_length,
                "cavitation": self.cavitation, "boundary": self.boundary, "boundary_threshold": self.boundary_threshold,
                "diffusion": self.diffusion, "interval_steps": self.interval, "boundary_force": self.boundary_force,
                "crack_drainage": self.crack_drainage}

    def _core(self) -> dict:
        """The fields as the compiled core takes them."""
        return {name: getattr(self, name) for name in self.__dataclass_fields__}


#: The paper's pore water (Dai, Li & Li 2022, Sec. 3.2): M = 2 GPa, k = 1e-15 m^2, mu = 1e-3 Pa s
#: (D = 2e-3 m^2/s), alpha_B = 1, h = 1.4 mm (search radius 2.8 mm).
SEAWATER = PoreFluid()
