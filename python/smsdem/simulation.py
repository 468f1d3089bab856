"""A bonded-particle simulation driven from Python: build it from arrays, step or run it, read its
state and records as numpy arrays (SI units, forces per metre of thickness)."""

from __future__ import annotations

import math

import numpy as np

from . import _core
from . import _validate as check
from .materials import LinearContact, ParallelBond, PoreFluid

BOND_DTYPE = np.dtype(
    [("i", np.int64), ("j", np.int64), ("intact", np.bool_),
     ("normal_force", np.float64), ("shear_force", np.float64), ("moment", np.float64)]
)
CRACK_DTYPE = np.dtype(
    [("time", np.float64), ("step", np.int64), ("x", np.float64), ("y", np.float64), ("mode", "U7"),
     ("i", np.int64), ("j", np.int64), ("nx", np.float64), ("ny", np.float64)]
)
WALL_HISTORY_DTYPE = np.dtype(
    [("time", np.float64), ("dx", np.float64), ("dy", np.float64), ("fx", np.float64), ("fy", np.float64)]
)


def _frozen(a: np.ndarray) -> np.ndarray:
    a.flags.writeable = False
    return a


def _records(dtype: np.dtype, columns: dict) -> np.ndarray:
    n = len(next(iter(columns.values())))
    out = np.empty(n, dtype=dtype)
    for name, values in columns.items():
        out[name] = values
    return _frozen(out)


class Wall:
    """A rigid polygon wall of a simulation, moving with a prescribed velocity.

    Obtained from :meth:`Simulation.add_wall`. `force` is the force of the particles on the wall
    during the last step, N/m (its reaction on the particles is the opposite).
    """

    def __init__(self, engine: _core.Engine, index: int):
        self._engine = engine
        self.index = index

    def _state(self) -> dict:
        return self._engine.wall(self.index)

    @property
    def force(self) -> np.ndarray:
        """Force of the particles on the wall in the last step, (2,) N/m."""
        return _frozen(np.array(self._state()["force"]))

    @property
    def velocity(self) -> np.ndarray:
        """Prescribed velocity, (2,) m/s; assign to change it between steps."""
        return _frozen(np.array(self._state()["velocity"]))

    @velocity.setter
    def velocity(self, value) -> None:
        v = check.points("velocity", [value], 1)[0]
        self._engine.set_wall_velocity(self.index, (float(v[0]), float(v[1])))

    @property
    def vertices(self) -> np.ndarray:
        """Current vertices, (k, 2) m."""
        return _frozen(self._state()["vertices"])

    @property
    def displacement(self) -> np.ndarray:
        """Displacement since creation, (2,) m."""
        return _frozen(np.array(self._state()["displacement"]))

    @property
    def friction(self) -> float:
        """Coulomb friction coefficient of particle-wall contacts, dimensionless."""
        return self._state()["friction"]

    @property
    def history(self) -> np.ndarray:
        """Force history: one record per `record_interval` steps with fields time (s), dx, dy
        (displacement, m) and fx, fy (mean force on the wall over the interval, N/m)."""
        h = self._engine.wall_history(self.index)
        d, f = h["displacement"], h["force"]
        return _records(WALL_HISTORY_DTYPE, {"time": h["time"], "dx": d[:, 0], "dy": d[:, 1], "fx": f[:, 0], "fy": f[:, 1]})


class Simulation:
    """A 2D bonded-particle DEM simulation (PFC linear contacts and parallel bonds).

    Build one with :meth:`from_particles`. State arrays are read-only copies; records (cracks,
    energy, wall histories) accumulate as the run goes and survive an error.
    """

    def __init__(
        self, engine: _core.Engine, *, soft: np.ndarray, contact: LinearContact, bond: ParallelBond | None,
        fluid: PoreFluid | None,
    ):
        self._engine = engine
        self._soft = _frozen(soft)
        self.contact = contact
        self.bond = bond
        self.fluid = fluid
        self._walls: list[Wall] = []

    @classmethod
    def from_particles(
        cls,
        positions,
        radii,
        *,
        density: float,
        contact: LinearContact,
        bond: ParallelBond | None = None,
        damping: float = 0.0,
        velocities=None,
        angular_velocities=None,
        fixed=None,
        bond_pairs=None,
        bond_gap: float | None = None,
        soft=None,
        soft_factor: float = 0.05,
        soft_rule: str = "either",
        dt: float | None = None,
        skin: float | None = None,
        record_interval: int = 1,
        threads: int | None = None,
        fluid: PoreFluid | None = None,
        ambient_pressure: float = 0.0,
        porosity: float | None = None,
    ) -> "Simulation":
        """Build a simulation from particle arrays.

        Parameters
        ----------
        positions : (n, 2) array, m
        radii : (n,) array, m
        density : float, kg/m^3
        contact : LinearContact
        bond : ParallelBond, optional; needed when bonds are installed.
        damping : float
            PFC local damping coefficient alpha in [0, 1), dimensionless.
        velocities : (n, 2) array, m/s, optional
            Initial velocities; for fixed particles the velocity they keep.
        angular_velocities : (n,) array, rad/s, optional
        fixed : (n,) bool array, optional
            Particles that move with their prescribed velocity and ignore forces.
        bond_pairs : (m, 2) int array, optional
            Particle pairs to bond, stress-free.
        bond_gap : float, m, optional
            Instead of `bond_pairs`, bond every pair whose surface gap is below this.
        soft : (n,) bool array, optional
            Soft particles of the mixed-bond model: soft bonds have both strengths times `soft_factor`.
        soft_factor : float
            Strength factor of soft bonds, dimensionless, in (0, 1].
        soft_rule : str
            Which bonds are soft: "either" (touching a soft particle; physics.md's reading of the paper)
            or "both" (joining two soft particles).
        dt : float, s, optional
            Time step; default 0.8 times the critical estimate. A larger one than the estimate is refused.
        skin : float, m, optional
            Verlet skin; default a quarter of the smallest radius.
        record_interval : int
            Steps per record of the wall force histories (each the mean over the interval).
        threads : int, optional
            Worker threads for this simulation; default rayon's pool (RAYON_NUM_THREADS or all cores).
        fluid : PoreFluid, optional
            Saturate the particles with this pore fluid (two-way coupled); default dry.
        ambient_pressure : float
            Gauge water pressure around the specimen, Pa: the initial pore pressure and the value
            held on the free surface (0 = atmosphere, 30e6 = about 3,000 m of water).
        porosity : float, optional
            Initial 2D porosity n0 for the fluid's volumes pi R^2 t / (1 - n0), dimensionless; default
            estimated with the kernel.
        """
        if not isinstance(contact, LinearContact):
            raise ValueError(f"contact: expected a LinearContact, got {type(contact).__name__}")
        if bond is not None and not isinstance(bond, ParallelBond):
            raise ValueError(f"bond: expected a ParallelBond or None, got {type(bond).__name__}")
        if fluid is not None and not isinstance(fluid, PoreFluid):
            raise ValueError(f"fluid: expected a PoreFluid or None, got {type(fluid).__name__}")
        x = check.points("positions", positions)
        n = len(x)
        r = check.per_particle("radii", radii, n)
        soft_mask = np.zeros(n, bool) if soft is None else check.per_particle("soft", soft, n, dtype=bool)
        check.in_range("soft_factor", soft_factor, 0.0, 1.0, "-", hi_open=False)
        pairs = cls._bond_pairs(x, r, bond, bond_pairs, bond_gap)
        kwargs = {}
        if len(pairs):
            # "clip": a pair pointing past the particles is refused by the core, naming it.
            ends = soft_mask.take(pairs, mode="clip")
            if soft_rule not in ("either", "both"):
                raise ValueError(f'soft_rule: "either" or "both", got {soft_rule!r}')
            is_soft = ends.any(axis=1) if soft_rule == "either" else ends.all(axis=1)
            factor = np.where(is_soft, soft_factor, 1.0)
            kwargs.update(
                bond_pairs=pairs,
                bond_tensile=bond.tensile_strength * factor,
                bond_cohesion=bond.cohesion * factor,
            )
        if bond is not None:
            kwargs.update(
                bond_modulus=bond.modulus,
                bond_stiffness_ratio=bond.stiffness_ratio,
                bond_radius_multiplier=bond.radius_multiplier,
                bond_moment_factor=bond.moment_factor,
                bond_tan_friction=bond.tan_friction,
            )
        engine = _core.Engine(
            x,
            r,
            density=check.number("density", density, "kg/m^3"),
            contact_modulus=contact.modulus,
            contact_stiffness_ratio=contact.stiffness_ratio,
            contact_friction=contact.friction,
            damping=check.number("damping", damping, "-"),
            velocities=None if velocities is None else check.points("velocities", velocities, n),
            angular_velocities=None if angular_velocities is None else check.per_particle("angular_velocities", angular_velocities, n),
            fixed=None if fixed is None else check.per_particle("fixed", fixed, n, dtype=bool),
            dt=None if dt is None else check.number("dt", dt, "s"),
            skin=None if skin is None else check.number("skin", skin, "m"),
            record_interval=cls._count("record_interval", record_interval),
            threads=None if threads is None else cls._count("threads", threads),
            fluid=None if fluid is None else fluid._core(),
            ambient_pressure=check.number("ambient_pressure", ambient_pressure, "Pa"),
            porosity=None if porosity is None else check.in_range("porosity", porosity, 0.0, 1.0, "-"),
            **kwargs,
        )
        return cls(engine, soft=soft_mask, contact=contact, bond=bond, fluid=fluid)

    @staticmethod
    def _count(name: str, value, minimum: int = 1) -> int:
        if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or value < minimum:
            raise ValueError(f"{name}: expected a whole number >= {minimum}, got {value!r}")
        return int(value)

    @staticmethod
    def _bond_pairs(x, r, bond, bond_pairs, bond_gap) -> np.ndarray:
        if bond_pairs is not None and bond_gap is not None:
            raise ValueError("bond_pairs, bond_gap: give one or the other, not both")
        if bond_gap is not None:
            pairs = _core.pairs_within(x, r, check.non_negative("bond_gap", bond_gap, "m"))
        elif bond_pairs is not None:
            pairs = check.index_pairs("bond_pairs", bond_pairs)
        elif bond is not None:
            raise ValueError("bond: a ParallelBond was given but no bonds asked for; pass bond_pairs or bond_gap")
        else:
            pairs = np.zeros((0, 2), dtype=np.int64)
        if len(pairs) and bond is None:
            raise ValueError("bond: bonds were asked for (bond_pairs or bond_gap) but no ParallelBond was given")
        return pairs

    # -- stepping ---------------------------------------------------------------------------------

    def step(self, n: int = 1) -> None:
        """Advance `n` steps. Raises DivergenceError (records kept) if the state becomes non-physical."""
        self._engine.step(self._count("n", n, minimum=0))

    def run(self, duration: float, progress: bool = False) -> None:
        """Advance by `duration` seconds of simulated time (whole steps), optionally with a
        progress bar showing simulated time, steps per second and the time left."""
        duration = check.non_negative("duration", duration, "s")
        steps = math.ceil(duration / self.dt - 1e-9)
        if not progress:
            self._engine.step(steps)
            return
        from tqdm import tqdm

        chunk = max(1, steps // 200)
        with tqdm(total=steps, unit="step", desc="smsdem", dynamic_ncols=True) as bar:
            done = 0
            while done < steps:
                k = min(chunk, steps - done)
                self._engine.step(k)
                done += k
                bar.set_postfix_str(f"t = {self.time:.4g} s")
                bar.update(k)

    # -- walls ------------------------------------------------------------------------------------

    def add_wall(self, vertices, velocity=(0.0, 0.0), friction: float | None = None) -> Wall:
        """Add a rigid wall: 2 vertices make a segment, 3 or more a closed polygon (m). It moves with
        `velocity` (m/s); `friction` (dimensionless) defaults to the particle contact's."""
        v = check.points("vertices", vertices)
        vel = check.points("velocity", [velocity], 1)[0]
        mu = self.contact.friction if friction is None else check.non_negative("friction", friction, "-")
        index = self._engine.add_wall(v, (float(vel[0]), float(vel[1])), mu)
        wall = Wall(self._engine, index)
        self._walls.append(wall)
        return wall

    @property
    def walls(self) -> list[Wall]:
        return list(self._walls)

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
        return _frozen(self._engine.positions())

    @property
    def velocities(self) -> np.ndarray:
        """Velocities at the last half step, (n, 2) m/s."""
        return _frozen(self._engine.velocities())

    def set_velocities(self, velocities) -> None:
        """Replace all velocities, (n, 2) m/s (for fixed particles: their prescribed motion)."""
        self._engine.set_velocities(check.points("velocities", velocities, len(self)))

    @property
    def angular_velocities(self) -> np.ndarray:
        """Angular velocities at the last half step, (n,) rad/s."""
        return _frozen(self._engine.angular_velocities())

    @property
    def rotations(self) -> np.ndarray:
        """Rotation angles, (n,) rad, counter-clockwise positive."""
        return _frozen(self._engine.rotations())

    @property
    def forces(self) -> np.ndarray:
        """Resultant contact and bond force of the last step, before damping, (n, 2) N/m."""
        return _frozen(self._engine.forces())

    @property
    def torques(self) -> np.ndarray:
        """Resultant moment of the last step, before damping, (n,) N m/m."""
        return _frozen(self._engine.torques())

    @property
    def radii(self) -> np.ndarray:
        """Radii, (n,) m."""
        return _frozen(self._engine.radii())

    @property
    def masses(self) -> np.ndarray:
        """Masses, (n,) kg per metre of thickness."""
        return _frozen(self._engine.masses())

    @property
    def fixed(self) -> np.ndarray:
        """Fixed-particle flags, (n,) bool."""
        return _frozen(self._engine.fixed())

    @property
    def soft(self) -> np.ndarray:
        """Soft-particle flags of the mixed-bond model, (n,) bool."""
        return self._soft

    @property
    def bonds(self) -> np.ndarray:
        """One record per bond, sorted by (i, j) with i < j: i, j, intact, normal_force (N/m, tension
        positive), shear_force (N/m), moment (N m/m)."""
        return _records(BOND_DTYPE, self._engine.bonds())

    @property
    def cracks(self) -> np.ndarray:
        """The crack log, one record per broken bond: time (s), step, x, y (m), mode ("tensile" or
        "shear"), i, j, and the bond normal nx, ny."""
        c = self._engine.cracks()
        c["mode"] = np.where(c.pop("tensile"), "tensile", "shear")
        return _records(CRACK_DTYPE, c)

    # -- pore fluid -------------------------------------------------------------------------------

    def _fluid(self, key: str):
        f = self._engine.fluid()
        return None if f is None else f[key]

    @property
    def pore_pressure(self) -> np.ndarray | None:
        """Pore pressure (gauge) on each particle, (n,) Pa; None when dry."""
        p = self._fluid("pressure")
        return None if p is None else _frozen(p)

    def set_pore_pressure(self, values) -> None:
        """Replace the pore pressures, (n,) Pa; free-surface particles stay at the ambient pressure."""
        self._engine.set_pore_pressure(check.per_particle("pore_pressure", values, len(self)))

    @property
    def boundary(self) -> np.ndarray | None:
        """Free-surface flags of the pore-pressure solver, (n,) bool; None when dry."""
        b = self._fluid("boundary")
        return None if b is None else _frozen(b)

    @property
    def fluid_force(self) -> np.ndarray | None:
        """Pore-pressure coupling force on each particle, -grad p pi R^2 t, (n, 2) N/m; None when dry."""
        f = self._fluid("force")
        return None if f is None else _frozen(f)

    @property
    def strain_rate(self) -> np.ndarray | None:
        """Volumetric strain rate the fluid saw at its last update, (n,) 1/s; None when dry."""
        e = self._fluid("strain_rate")
        return None if e is None else _frozen(e)

    def interpolate(self, values) -> np.ndarray | None:
        """Shepard interpolation (the paper's Eq. 10) of one value per particle over the fluid's
        kernel, weighted by the particle volumes: a smoothed field, (n,) in the unit of `values`.
        None when dry."""
        out = self._engine.interpolate(check.per_particle("values", values, len(self)))
        return None if out is None else _frozen(out)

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
        """Wall-clock seconds spent so far in each stage of the step."""
        return self._engine.stage_times()
