"""A bonded-particle simulation driven from Python: build it from arrays, step or run it, read its
state and records as numpy arrays (SI units, forces per metre of thickness)."""

from __future__ import annotations

import math
import warnings

import numpy as np

from . import _core
from . import _validate as check
from . import backend as backends
from . import mixed_bonds
from .materials import LinearContact, ParallelBond
from .pore_fluid import PoreFluid
from .records import frozen
from .state import State
from .wall import Wall

#: What a fluid updated every few steps does to moving particles: its coupling force, held that
#: long, is a delayed stiffness as large as the contacts', and it feeds them energy.
_SUB_CYCLING_WARNING = (
    "fluid.interval: {interval} DEM steps a fluid update hold its coupling force on moving particles that long, "
    "which feeds them energy: at an interval of 3 a free wet block shaken at 0.1 m/s moves at 4 m/s 6,000 steps "
    "later, the water having done 3,000 times the shake's energy of work on it (at 1 it calms), and a cut's mean force moves by up to 90 % at 2 "
    "(benchmarks/RESULTS.md, \"Fluid sub-cycling changes the cut\"); 1, the default, is the tested coupling")


def steps_in(duration: float, dt: float) -> int:
    """The whole steps of `dt` (s) that take `duration` (s), rounded up but for rounding's dust."""
    return math.ceil(duration / dt - 1e-9)


class Simulation(State):
    """A 2D bonded-particle DEM simulation (PFC linear contacts and parallel bonds).

    `Simulation(specimen, cutter, ...)` builds the paper's cutting case; :meth:`from_particles`
    builds any other from arrays. State arrays are read-only copies; records (cracks,
    energy, wall histories) accumulate as the run goes and survive an error.
    """

    def __init__(
        self,
        specimen,
        cutter=None,
        *,
        fluid: PoreFluid | None = None,
        ambient_pressure: float = 0.0,
        backend: str = "auto",
        damping: float | None = None,
        settle: float = 2e-4,
        record_spacing: float = 1e-5,
        snapshot_interval: float = 5e-3,
        dt: float | None = None,
        threads: int | None = None,
    ):
        """The paper's cutting case: `specimen` with its right and bottom edges fixed, cut by
        `cutter` (a smsdem.Cutter) starting just left of it.

        Parameters
        ----------
        specimen : Specimen
        cutter : Cutter
        fluid : PoreFluid, optional
            Saturate the rock with this pore fluid (two-way coupled); default dry.
        ambient_pressure : float
            Gauge water pressure around the rock, Pa, 0 or 1 kPa to 200 MPa (30e6 is about 3,000 m of
            water; under 1 kPa is refused as MPa typed for Pa); it acts through the pore fluid, so 0
            unless `fluid` is given.
        backend : str
            Where the pore-pressure passes run: "auto" (a hardware GPU if there is one, else the
            CPU), "cpu" or "gpu" (any adapter, lavapipe included); smsdem.backend explains.
        damping : float, optional
            PFC local damping, dimensionless in [0, 1); default CUTTING_DAMPING (0.1). The run's
            summary gives it (case's damping).
        settle : float
            Simulated time, s, the rock settles with the cutter at rest before the cut starts.
        record_spacing : float
            Cut distance per tool-force record, m (each record is the mean over its steps).
        snapshot_interval : float
            Simulated time between snapshots of the state, s (the paper: 0.005 s).
        dt : float, optional
            Time step, s; default 0.8 times the critical estimate. One above the estimate, or under
            1e-4 of it, is refused.
        threads : int, optional
            Worker threads; default rayon's pool (RAYON_NUM_THREADS or all cores), or one thread
            for fewer than 1,300 particles, where that is faster.
        """
        from .cutting import CUTTING_DAMPING, CuttingCase
        from .specimen import Specimen

        check.instance("specimen", specimen, Specimen)
        if cutter is None:
            raise ValueError("cutter: a cutting simulation needs a smsdem.Cutter (Simulation.from_particles builds others)")
        check.instance("fluid", fluid, PoreFluid, optional=True)  # before the case, which describes it
        damping = check.in_range("damping", CUTTING_DAMPING if damping is None else damping, 0.0, 1.0, "-")
        case = CuttingCase(specimen, cutter, settle=settle, record_spacing=record_spacing,
                           snapshot_interval=snapshot_interval, ambient_pressure=ambient_pressure, fluid=fluid,
                           damping=damping)
        built = specimen.simulation(
            fixed=case.fixed, damping=damping, fluid=fluid,
            ambient_pressure=ambient_pressure, porosity=specimen.porosity if fluid is not None else None, dt=dt,
            threads=threads, backend=backend,
        )
        self._attach(built._engine, soft=built.soft, contact=built.contact, bond=built.bond, fluid=fluid, case=case,
                     backend=backend)
        case.start(self)

    def _attach(self, engine: _core.Engine, *, soft: np.ndarray, contact: LinearContact, bond: ParallelBond | None,
                fluid: PoreFluid | None, case=None, backend: str = "auto") -> None:
        self._engine = engine
        self._backend_request = backend
        self._soft = frozen(soft)
        self.contact = contact
        self.bond = bond
        self.fluid = fluid
        self._walls: list[Wall] = []
        self._case = case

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
        backend: str = "auto",
    ) -> "Simulation":
        """Build a simulation from particle arrays.

        Parameters
        ----------
        positions : (n, 2) array, m
        radii : (n,) array, m
        density : float, kg/m^3 (100 to 30,000: a rock's)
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
            Time step; default 0.8 times the critical estimate. One above the estimate, or under 1e-4 of it
            (ten thousand steps where one would do), is refused. Fixed for the run (PFC estimates it
            every cycle): the estimate sums each disk's contacts and bonds when it is built, and a
            wall contact on every disk, so a loose assembly that packs tighter later may need a
            smaller one (a divergence says so). At 0.8 of it a collision's restitution under local
            damping 0.7 is off by about 40 % (0.1: 1 %); at 0.1 of it, under 1 % at any damping.
        skin : float, m, optional
            Verlet skin; default a quarter of the smallest radius; at most the largest diameter.
        record_interval : int
            Steps per record of the wall force histories (each the mean over the interval).
        threads : int, optional
            Worker threads for this simulation; default rayon's pool (RAYON_NUM_THREADS or all
            cores), or one thread for fewer than 1,300 particles, where that is faster.
        fluid : PoreFluid, optional
            Saturate the particles with this pore fluid (two-way coupled); default dry.
        ambient_pressure : float
            Gauge water pressure around the specimen, Pa, 0 or 1 kPa to 200 MPa: the initial pore
            pressure and the value held on the free surface (0 = atmosphere, 30e6 = about 3,000 m of
            water). It acts through the pore fluid alone, so a dry simulation refuses any but 0.
        porosity : float, optional
            Initial 2D porosity n0 for the fluid's volumes pi R^2 t / (1 - n0), dimensionless; default
            estimated with the kernel.
        backend : str
            Where the pore-pressure passes run: "auto", "cpu" or "gpu" (smsdem.backend explains).
        """
        check.instance("contact", contact, LinearContact)
        check.instance("bond", bond, ParallelBond, optional=True)
        check.instance("fluid", fluid, PoreFluid, optional=True)
        ambient = check.water_pressure("ambient_pressure", ambient_pressure)
        if fluid is None and ambient != 0:
            # The water's pressure reaches the grains only through the pore fluid's gradient.
            raise ValueError(f"ambient_pressure: {ambient:g} Pa acts on the rock only through a pore fluid, and a dry "
                             "simulation has none; give fluid (e.g. smsdem.SEAWATER) or leave ambient_pressure at 0")
        if fluid is None and porosity is not None:
            raise ValueError(f"porosity: {porosity!r} sets the pore fluid's volumes, and a dry simulation has none; "
                             "give fluid (e.g. smsdem.SEAWATER) or leave porosity out")
        x = check.points("positions", positions)
        n = len(x)
        r = check.per_particle("radii", radii, n)
        soft_mask = np.zeros(n, bool) if soft is None else check.per_particle("soft", soft, n, dtype=bool)
        soft_factor = check.in_range("soft_factor", soft_factor, 0.0, 1.0, "-", lo_open=True, hi_open=False)
        pairs = mixed_bonds.bond_pairs(x, r, bond, bond_pairs, bond_gap)
        kwargs = mixed_bonds.engine_arguments(pairs, bond, soft_mask, soft_factor, soft_rule)
        fixed = None if fixed is None else check.per_particle("fixed", fixed, n, dtype=bool)
        if fluid is not None and fluid.interval > 1 and (fixed is None or not fixed.all()):
            warnings.warn(_SUB_CYCLING_WARNING.format(interval=fluid.interval), RuntimeWarning, stacklevel=backends.callers_level())
        on_gpu = backends.resolve(backend, wet=fluid is not None)
        engine = _core.Engine(
            x,
            r,
            density=check.density("density", density),
            contact_modulus=contact.modulus,
            contact_stiffness_ratio=contact.stiffness_ratio,
            contact_friction=contact.friction,
            damping=check.number("damping", damping, "-"),
            velocities=None if velocities is None else check.points("velocities", velocities, n),
            angular_velocities=None if angular_velocities is None else check.per_particle("angular_velocities", angular_velocities, n),
            fixed=fixed,
            dt=None if dt is None else check.number("dt", dt, "s"),
            skin=None if skin is None else check.number("skin", skin, "m"),
            record_interval=check.whole("record_interval", record_interval),
            threads=None if threads is None else check.whole("threads", threads),
            fluid=None if fluid is None else fluid._core(),
            ambient_pressure=ambient,
            porosity=None if porosity is None else check.in_range("porosity", porosity, 0.0, 1.0, "-"),
            **kwargs,
        )
        if on_gpu:
            engine.use_gpu()
        sim = cls.__new__(cls)
        sim._attach(engine, soft=soft_mask, contact=contact, bond=bond, fluid=fluid, backend=backend)
        return sim

    # -- stepping ---------------------------------------------------------------------------------

    def step(self, n: int = 1) -> None:
        """Advance `n` steps. Raises DivergenceError (records kept) if the state becomes non-physical."""
        self._engine.step(check.whole("n", n, minimum=0))

    def run(self, duration: float | None = None, *, distance: float | None = None, progress: bool = False):
        """Advance by `duration` seconds of simulated time (whole steps), or, in a cutting
        simulation, by `distance` metres of cut. `progress` shows a bar with the simulated time
        (the cut distance when cutting), steps per second and the time left.

        A cutting simulation settles first (on the first call) and returns a Result; Ctrl-C stops
        it between chunks of steps with everything recorded kept (Result.run["interrupted"]), and
        a DivergenceError carries the Result so far as its `result`. Otherwise returns None.
        """
        progress = check.flag("progress", progress)
        if self._case is not None:
            return self._case.run(self, distance, duration, progress)
        if distance is not None:
            raise ValueError("distance: only a cutting simulation (built with a Cutter) runs by distance; give duration")
        if duration is None:
            raise ValueError("duration: how long to run, s")
        duration = check.non_negative("duration", duration, "s")
        steps = steps_in(duration, self.dt)
        if not progress:
            self._engine.step(steps)
            return None
        from .progress import step_bar

        chunk = max(1, steps // 200)
        with step_bar(steps) as bar:
            done = 0
            while done < steps:
                k = min(chunk, steps - done)
                self._engine.step(k)
                done += k
                bar.set_postfix_str(f"t = {self.time:.4g} s")
                bar.update(k)
        return None

    def resume(self, *, progress: bool = False):
        """Go on with the cut this simulation was in when its checkpoint was taken, to the end
        that run was aiming at; returns the Result (cutting simulations only)."""
        if self._case is None:
            raise ValueError("resume: only a cutting simulation (built with a Cutter) has a cut to resume")
        return self._case.resume(self, check.flag("progress", progress))

    @property
    def cutter(self) -> Wall | None:
        """The cutter's wall in a cutting simulation, else None."""
        return None if self._case is None else self._case.tool

    @property
    def backend(self) -> str:
        """Where the pore-pressure passes run: "cpu", or "gpu: " and the adapter; "none" for a
        dry simulation."""
        return self._engine.backend

    @property
    def damping(self) -> float:
        """PFC's local damping coefficient alpha this simulation runs with, dimensionless in [0, 1)."""
        return self._engine.damping

    @property
    def diffusion_substeps(self) -> int | None:
        """Explicit steps each fluid update integrates the pore pressure in (None without a fluid):
        1, unless the rock drains too fast for one step to stay stable (PoreFluid's permeability)."""
        return self._engine.diffusion_substeps

    # -- checkpoints ------------------------------------------------------------------------------

    def save_checkpoint(self, path):
        """Write the whole state to `path` (.npz): continuing from it with `load_checkpoint` gives
        bit-identical results to running on. Returns the path."""
        from . import checkpoint

        return checkpoint.save(self, path)

    @classmethod
    def load_checkpoint(cls, path, backend: str | None = None) -> "Simulation":
        """The simulation saved by `save_checkpoint`, its fluid passes on `backend` (default: as
        the saved one asked); a damaged or foreign file raises ValueError, a missing one FileNotFoundError."""
        from . import checkpoint

        return checkpoint.load(path, backend)

    # -- walls ------------------------------------------------------------------------------------

    def add_wall(self, vertices, velocity=(0.0, 0.0), friction: float | None = None) -> Wall:
        """Add a rigid wall: 2 vertices make a segment, 3 or more a closed polygon (m). It moves with
        `velocity` (m/s); `friction` (dimensionless) defaults to the particle contact's."""
        v = check.points("vertices", vertices)
        vel = check.points("velocity", [velocity], 1)[0]
        mu = self.contact.friction if friction is None else check.non_negative("friction", friction, "-")
        self._engine.add_wall(v, (float(vel[0]), float(vel[1])), mu)
        return self._register_wall()

    def _register_wall(self) -> Wall:
        """The handle of the core's next unregistered wall."""
        wall = Wall(self._engine, len(self._walls))
        self._walls.append(wall)
        return wall

    @property
    def walls(self) -> list[Wall]:
        """The walls in the order they were added (`add_wall`): their force, velocity, vertices and
        force history (smsdem.wall.Wall)."""
        return list(self._walls)
