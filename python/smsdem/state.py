"""A simulation's state and records, read from its compiled engine as numpy arrays (SI units,
forces per metre of thickness): the part of `Simulation` that reads, apart from the part that
builds and steps."""

from __future__ import annotations

import numpy as np

from . import _validate as check
from .records import BOND_DTYPE, CONTACT_DTYPE, CRACK_DTYPE, frozen, structured


class State:
    """The arrays of `self._engine` (a compiled engine): read-only copies of the state, and the
    records, which accumulate as the run goes and survive an error."""

    # -- state ------------------------------------------------------------------------------------

    def __len__(self) -> int:
        return self._engine.len

    @property
    def time(self) -> float:
        """Simulated time, s."""
        return self._engine.time

    @property
    def dt(self) -> float:
        """Time step, s."""
        return self._engine.dt

    @property
    def critical_dt(self) -> float:
        """The critical time step estimate at creation, s."""
        return self._engine.critical_dt

    @property
    def steps(self) -> int:
        """Steps taken."""
        return self._engine.steps

    @property
    def positions(self) -> np.ndarray:
        """Centres, (n, 2) m."""
        return frozen(self._engine.positions())

    @property
    def velocities(self) -> np.ndarray:
        """Velocities at the last half step, (n, 2) m/s."""
        return frozen(self._engine.velocities())

    def set_velocities(self, velocities) -> None:
        """Replace all velocities, (n, 2) m/s (for fixed particles: their prescribed motion)."""
        self._engine.set_velocities(check.points("velocities", velocities, len(self)))

    @property
    def angular_velocities(self) -> np.ndarray:
        """Angular velocities at the last half step, (n,) rad/s."""
        return frozen(self._engine.angular_velocities())

    @property
    def rotations(self) -> np.ndarray:
        """Rotation angles, (n,) rad, counter-clockwise positive."""
        return frozen(self._engine.rotations())

    @property
    def forces(self) -> np.ndarray:
        """Resultant force of the last step (bonds, contacts, walls and the pore pressure), before
        damping, (n, 2) N/m."""
        return frozen(self._engine.forces())

    @property
    def torques(self) -> np.ndarray:
        """Resultant moment of the last step, before damping, (n,) N m/m."""
        return frozen(self._engine.torques())

    @property
    def radii(self) -> np.ndarray:
        """Radii, (n,) m."""
        return frozen(self._engine.radii())

    @property
    def masses(self) -> np.ndarray:
        """Masses, (n,) kg per metre of thickness."""
        return frozen(self._engine.masses())

    @property
    def fixed(self) -> np.ndarray:
        """Fixed-particle flags, (n,) bool."""
        return frozen(self._engine.fixed())

    @property
    def soft(self) -> np.ndarray:
        """Soft-particle flags of the mixed-bond model, (n,) bool."""
        return self._soft

    @property
    def bonds(self) -> np.ndarray:
        """One record per bond, sorted by (i, j) with i < j: i, j, intact, normal_force (N/m, tension
        positive), shear_force (N/m, on j along s, the unit normal from i to j turned 90 degrees
        counter-clockwise; on i the opposite), moment (N m/m, on j; on i the opposite): the last
        force pass's loads, incremental as PFC's (from the positions before the step's move)."""
        return structured(BOND_DTYPE, self._engine.bonds())

    @property
    def contacts(self) -> np.ndarray:
        """One record per touching pair of disks, sorted by (i, j) with i < j: i, j, normal_force
        (N/m, compression positive), shear_force (N/m, on j along s, as in `bonds`): the last force
        pass's, a bonded pair's contact beside its bond (a wall's contacts sum into its `force`)."""
        return structured(CONTACT_DTYPE, self._engine.contacts())

    @property
    def cracks(self) -> np.ndarray:
        """The crack log, one record per broken bond: time (s) and step (0 the first) of the step
        whose force pass broke it, at its start, x, y (m), mode ("tensile" or "shear"), i, j, and
        the bond normal nx, ny."""
        c = self._engine.cracks()
        c["mode"] = np.where(c.pop("tensile"), "tensile", "shear")
        return structured(CRACK_DTYPE, c)

    # -- pore fluid -------------------------------------------------------------------------------

    def _fluid(self, key: str):
        f = self._engine.fluid()
        return None if f is None else f[key]

    @property
    def pore_pressure(self) -> np.ndarray | None:
        """Pore pressure (gauge) on each particle, (n,) Pa; None when dry."""
        p = self._fluid("pressure")
        return None if p is None else frozen(p)

    def set_pore_pressure(self, values) -> None:
        """Replace the pore pressures, (n,) Pa; free-surface particles stay at the ambient pressure."""
        self._engine.set_pore_pressure(check.per_particle("pore_pressure", values, len(self)))

    @property
    def boundary(self) -> np.ndarray | None:
        """Free-surface flags of the pore-pressure solver, (n,) bool; None when dry."""
        b = self._fluid("boundary")
        return None if b is None else frozen(b)

    @property
    def drained(self) -> np.ndarray | None:
        """The grains held at the ambient pressure as the sea fills the cracks they border (PoreFluid's
        crack_drainage; all False without it), (n,) bool, each also a `boundary` one; None when dry."""
        d = self._fluid("drained")
        return None if d is None else frozen(d)

    @property
    def fluid_force(self) -> np.ndarray | None:
        """Pore-pressure coupling force on each particle, -grad p pi R^2 t, (n, 2) N/m; None when dry."""
        f = self._fluid("force")
        return None if f is None else frozen(f)

    @property
    def strain_rate(self) -> np.ndarray | None:
        """Volumetric strain rate the fluid saw at its last update, (n,) 1/s; None when dry."""
        e = self._fluid("strain_rate")
        return None if e is None else frozen(e)

    def interpolate(self, values) -> np.ndarray | None:
        """Shepard interpolation (the paper's Eq. 10) of one value per particle over the fluid's
        kernel, weighted by the particle volumes: a smoothed field, (n,) in the unit of `values`.
        None when dry."""
        out = self._engine.interpolate(check.per_particle("values", values, len(self)))
        return None if out is None else frozen(out)

    @property
    def porosity(self) -> float | None:
        """Initial 2D porosity used for the fluid's volumes; None when dry."""
        return self._fluid("porosity")

    @property
    def energy(self) -> dict[str, float]:
        """The energy ledger, J/m: kinetic, strain_contact, strain_bond (stored now); damping,
        friction, bond_break (dissipated or released so far); boundary_work (supplied by walls and
        fixed particles so far); fluid_work (done by the pore pressure on the particles so far);
        balance = stored + dissipated - supplied (constant when complete)."""
        return self._engine.energy()

    @property
    def neighbour_rebuilds(self) -> int:
        """How many times the Verlet lists were built so far."""
        return self._engine.neighbour_rebuilds

    @property
    def stage_times(self) -> dict[str, float]:
        """Wall-clock seconds spent so far in each stage of the step; on the GPU also the fluid's
        phases (fluid_upload, fluid_compute, fluid_download)."""
        return self._engine.stage_times()
