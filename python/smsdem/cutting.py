"""The cutting case (physics.md section 4; the paper's Sec. 4.2): a specimen with its right and
bottom edges fixed, a wedge cutter starting just left of it, and the loop that drives the cut,
takes snapshots and turns the records into a Result."""

from __future__ import annotations

import time as clock
import warnings
from dataclasses import dataclass

import numpy as np

from . import _validate as check
from . import analysis, theory
from .backend import callers_level
from .errors import DivergenceError
from .progress import cut_bar
from .simulation import steps_in
from .tools import Cutter

#: PFC local damping for dynamic cutting: low, so chips fly and the force history keeps its
#: saw-tooth (the lab tests' specimen.LAB_DAMPING, 0.7, would hold the chips back); physics.md section 1.
CUTTING_DAMPING = 0.1

#: A cut of more steps than this, ten times the paper-size cut (0.1 m at 1 m/s, about a million
#: steps, an hour on two cores), is told its length before it starts: it is most often a speed
#: typed in mm/s that was meant in m/s.
LONG_CUT_STEPS = 10_000_000

#: A cut's end state replaces a scheduled snapshot less than this fraction of the interval (or
#: two steps) before it.
END_SNAPSHOT_GAP = 0.01

#: Particles whose centres lie within this many largest radii of the right or bottom edge are fixed.
FIXED_LAYER = 2.0


@dataclass(frozen=True, eq=False)  # arrays: `==` is identity
class Snapshot:
    """The state at one instant: time (s), distance cut (m), positions (N, 2) m, velocities
    (N, 2) m/s, pore_pressure (N,) Pa gauge (above the atmosphere's: a grain at rest is at the
    ambient water pressure, Result.case["ambient_pressure_pa"], which its excess is measured
    from) and boundary (N,) bool (None when dry), fragment (N,) int labels (numbered afresh in
    each snapshot; Result.on_chips(k) says which particles are on chips), bond_intact (m,) bool,
    cutter (k, 2) m vertices."""

    def __repr__(self) -> str:
        # The arrays would fill a notebook's page.
        wet = "dry" if self.pore_pressure is None else "wet"
        return (f"<Snapshot at {self.time:.6g} s, {self.distance * 1e3:.3g} mm cut: {len(self.positions)} particles, "
                f"{int(self.bond_intact.sum())} intact bonds, {wet}>")

    time: float
    distance: float
    positions: np.ndarray
    velocities: np.ndarray
    pore_pressure: np.ndarray | None
    boundary: np.ndarray | None
    fragment: np.ndarray
    bond_intact: np.ndarray
    cutter: np.ndarray

    @property
    def tip(self) -> np.ndarray:
        """The cutter's tip, (2,) m: its polygon's first vertex (tools.wedge_polygon)."""
        return self.cutter[0]


def fixed_edges(positions: np.ndarray, outline: np.ndarray, r_max: float) -> np.ndarray:
    """The particles held in the cutting case: centres `positions` (N, 2) m within FIXED_LAYER
    times `r_max` (the largest radius, m) of the right or bottom edge of the block's `outline` (m).
    (N,) bool."""
    right, bottom = outline[:, 0].max(), outline[:, 1].min()
    layer = FIXED_LAYER * r_max
    return (positions[:, 0] > right - layer) | (positions[:, 1] < bottom + layer)


def max_cut(right_edge: float, start_tip_x: float, depth: float, r_max: float) -> float:
    """How far (m) a cutter whose tip starts at `start_tip_x` (m), cutting `depth` (m), may advance
    before its rake face comes within one cutting depth of the fixed layer (FIXED_LAYER times the
    largest radius `r_max`, m) at the block's `right_edge` (m)."""
    return right_edge - FIXED_LAYER * r_max - start_tip_x - 2.0 * depth


def check_depth(name: str, depth: float, height: float) -> None:
    """Refuse a cut `depth` (m) deeper than half the block's `height` (m), naming the parameter
    `name`: the fixed base under it would take the tool's thrust."""
    if depth > 0.5 * height:
        raise ValueError(f"{name}: {depth:g} m is more than half the block's height ({height:.4g} m)")


class CuttingCase:
    """Everything a Simulation needs to run a cut besides the engine: the cutter and where it
    starts, the fixed particles, the record and snapshot schedules, and the case description.

    `settle` is the settling time before the cut (s), `record_spacing` the tool's advance between
    force records (m), `snapshot_interval` the simulated time between snapshots (s),
    `ambient_pressure` the water's gauge pressure (Pa), `damping` the local damping
    (dimensionless) and `fluid` the PoreFluid (None: dry)."""

    def __init__(self, specimen, cutter: Cutter, *, settle: float, record_spacing: float, snapshot_interval: float,
                 ambient_pressure: float, damping: float, fluid=None):
        self.specimen = specimen
        self.cutter = check.instance("cutter", cutter, Cutter)
        self.settle = check.non_negative("settle", settle, "s")
        self.record_spacing = check.positive("record_spacing", record_spacing, "m")
        self.snapshot_interval = check.positive("snapshot_interval", snapshot_interval, "s")
        x, r, outline = specimen.positions, specimen.radii, specimen.outline
        self.fixed = fixed_edges(x, outline, specimen.rock.r_max)
        left, top = float((x[:, 0] - r).min()), float((x[:, 1] + r).max())
        height = top - float(outline[:, 1].min())
        check_depth("cutter.depth", cutter.depth, height)
        # The tip starts one largest radius clear of the block, so nothing touches before the cut.
        self.start_tip = np.array([left - specimen.rock.r_max, top - cutter.depth])
        self.engage_distance = float(left - self.start_tip[0] + cutter.depth)
        self.max_distance = max_cut(float(outline[:, 0].max()), float(self.start_tip[0]), cutter.depth, specimen.rock.r_max)
        if self.record_spacing > self.max_distance:
            raise ValueError(f"record_spacing: {self.record_spacing:g} m is longer than the longest cut of this block "
                             f"({self.max_distance:.4g} m): no record would be written")
        self.description = {
            "rock": specimen.rock.name,
            # All of the rock as run, a rock file's table (Rock.from_dict reads it): a preset's name
            # alone would not say which micro parameters a later version's preset replaced.
            "rock_parameters": specimen.rock.to_dict(),
            "seed": specimen.seed,  # the packing's; None for a specimen not packed by smsdem
            "ambient_pressure_pa": check.number("ambient_pressure", ambient_pressure, "Pa"),
            "width_m": float(np.ptp(outline[:, 0])),
            "height_m": float(np.ptp(outline[:, 1])),
            "depth_m": cutter.depth,
            "speed_m_per_s": cutter.speed,
            "tip_angle_deg": cutter.tip_angle,
            "inclination_deg": cutter.inclination,
            "rake_angle_deg": cutter.rake_angle,
            "tool_friction": cutter.friction,
            # Where cutting theory puts the peak force of this cut in the dry rock (its lab values).
            "cutting_theory_n_per_m": theory.for_cut(specimen.rock.macro, cutter.depth, cutter.rake_angle, cutter.friction),
            "engage_distance_m": self.engage_distance,
            "settle_s": self.settle,
            "damping": damping,  # PFC's local damping, which takes part of the tool's work
            "porosity": specimen.porosity,
            # The pore water's constants (None when dry): what the run's pressures followed.
            "fluid": None if fluid is None else fluid.description(),
        }
        self.snapshots: list[Snapshot] = []
        # Wall time (s) of the runs finished, and when the one in progress began (perf_counter).
        self.wall_time = 0.0
        self.running_since: float | None = None
        self.tool = None
        self.settled_at: float | None = None
        # The step the cut in progress aims at (what a resumed run goes on to).
        self.goal: int | None = None
        # Called with the simulation every `flush_every` seconds of wall time during a cut (a
        # checkpoint and the records so far, for a case run into a folder), but not after its
        # last chunk: Case.run sets `at_goal` beside it, and the end's checkpoint and result follow.
        self.flush = None
        self.flush_every = 600.0
        # Called with the simulation when a cut reaches its goal, before its end snapshot (the
        # end's checkpoint, which a longer cut goes on from as the uninterrupted one would).
        self.at_goal = None
        # Whether the cut in progress said as it started that it is too short (its end does not again).
        self.foretold_short = False

    def start(self, sim) -> None:
        """Place the cutter (at rest) and set the record interval for `sim`'s time step."""
        advance = self.cutter.speed * sim.dt
        # Shorter than a step, either would be every step: a mistyped unit (ms for s, um for mm)
        # that fills memory and disk with copies of one state.
        if self.snapshot_interval < sim.dt:
            raise ValueError(f"snapshot_interval: {self.snapshot_interval:g} s is shorter than the time step "
                             f"({sim.dt:.3g} s); give at least that")
        if self.record_spacing < advance:
            raise ValueError(f"record_spacing: {self.record_spacing:g} m is less than the tool's advance in one "
                             f"time step ({advance:.3g} m); give at least that")
        self.tool = sim.add_wall(self.cutter.polygon(self.start_tip), velocity=(0.0, 0.0), friction=self.cutter.friction)
        sim._engine.set_record_interval(max(1, round(self.record_spacing / advance)))

    def distance(self) -> float:
        return float(self.tool.displacement[0])

    def state(self, sim) -> Snapshot:
        """The state of `sim` now."""
        return Snapshot(
            time=sim.time, distance=self.distance(), positions=sim.positions, velocities=sim.velocities,
            pore_pressure=sim.pore_pressure, boundary=sim.boundary, fragment=sim._engine.fragments(),
            bond_intact=sim.bonds["intact"].copy(), cutter=self.tool.vertices,
        )

    def snapshot(self, sim, *, end: bool = False) -> None:
        """Keep the state now among the run's snapshots (once a time). At the `end` of a cut a
        scheduled snapshot a step or two before gives way to the end state: the cut's steps are
        its distance rounded up, the schedule's rounded to nearest, and two frames a step apart
        would be one picture twice in ParaView's time series."""
        if self.snapshots and self.snapshots[-1].time == sim.time:
            return
        near = max(END_SNAPSHOT_GAP * self.snapshot_interval, 2.5 * sim.dt)
        if end and len(self.snapshots) > 1 and sim.time - self.snapshots[-1].time < near:
            self.snapshots.pop()
        self.snapshots.append(self.state(sim))

    def elapsed(self) -> float:
        """Wall time (s) spent in this cut so far, the run in progress included: what a
        checkpoint taken mid-run carries on to the run that resumes it."""
        running = 0.0 if self.running_since is None else clock.perf_counter() - self.running_since
        return self.wall_time + running

    def steps_for(self, sim, distance, duration) -> int:
        if distance is None and duration is None:
            raise ValueError("run: give distance (m) or duration (s): how far or how long to cut")
        if distance is not None and duration is not None:
            raise ValueError("run: give distance (m) or duration (s), not both")
        if distance is not None:
            d = check.positive("distance", distance, "m")
            if self.distance() + d > self.max_distance:
                raise ValueError(f"distance: cutting {d} m more (to {self.distance() + d:.4g} m) would bring the tool "
                                 f"to the fixed right edge; at most {self.max_distance:.4g} m in all for this block")
            duration = d / self.cutter.speed
        duration = check.non_negative("duration", duration, "s")
        steps = steps_in(duration, sim.dt)
        self.foretell(sim, steps)
        settling = self.settle_steps(sim) if self.settled_at is None else 0
        if steps + settling > LONG_CUT_STEPS:
            settle = f", after {settling:.3g} steps of settling" if settling else ""
            warnings.warn(f"run: this cut is {steps:.3g} steps of {sim.dt:.3g} s ({duration:.3g} s of cutting at "
                          f"{self.cutter.speed:g} m/s{settle}), over ten times the paper-size cut's million (an hour "
                          f"on two cores); the paper cuts at high speed, and smsdem's default is 1 m/s", RuntimeWarning,
                          stacklevel=callers_level())
        return steps

    def extend_to(self, sim, distance: float) -> None:
        """Aim the cut in progress at `distance` (m) from where it settled, where that is past where
        it was aiming: at the step a cut of that distance run from the start ends at, so that it
        gives that cut's numbers. A distance it already aims at, or short of it, leaves it so."""
        self.goal = max(self.goal, round(self.settled_at / sim.dt) + steps_in(distance / self.cutter.speed, sim.dt))

    def foretell(self, sim, steps: int) -> None:
        """Say now whether a cut of `steps` more steps is too short to engage, or engaged over less
        than its depth (analysis.engagement_warning), not only at the end of the minutes or hours
        it takes; its end then says neither again (the two judge it alike but for the record
        spacing, which can put the last record just short of the engagement)."""
        planned = self.distance() + steps * sim.dt * self.cutter.speed
        short = analysis.engagement_warning(planned, self.engage_distance, self.cutter.depth,
                                            planned >= self.engage_distance)
        self.foretold_short = short is not None
        if short is not None:
            warnings.warn(short, RuntimeWarning, stacklevel=callers_level())

    def settle_steps(self, sim) -> int:
        return steps_in(self.settle, sim.dt)

    def run(self, sim, distance, duration, progress):
        """Settle (first call), then cut `distance` (m) or for `duration` (s); returns a Result."""
        steps = self.steps_for(sim, distance, duration)

        def plan():
            if self.settled_at is None:
                sim.step(self.settle_steps(sim))
                self.tool.velocity = (self.cutter.speed, 0.0)
                self.settled_at = sim.time
                self.snapshot(sim)
            self.goal = sim.steps + steps

        return self._drive(sim, plan, progress)

    def resume(self, sim, progress):
        """Go on with the cut a checkpoint was taken in, to the step it was aiming at."""
        if self.goal is None:
            raise ValueError("resume: this simulation has no cut in progress to resume; use run(distance=...)")
        self.foretell(sim, self.goal - sim.steps)
        return self._drive(sim, lambda: None, progress)

    def _drive(self, sim, plan, progress):
        """`plan`, then step to `goal`. Ctrl-C stops between chunks and the Result says it was
        interrupted; a divergence raises with the Result so far attached."""
        from .result import Result

        # What the records' summary needs, imported before the cut: a Ctrl-C or SIGTERM landing in
        # an import (the first checkpoint's) leaves the module half made, and the save that
        # follows failed on it.
        import scipy.signal  # noqa: F401

        self.running_since = clock.perf_counter()
        interrupted, error = False, None
        try:
            plan()
            self._cut(sim, self.goal - sim.steps, progress)
        except KeyboardInterrupt:
            interrupted = True
        except DivergenceError as e:
            error = e
        finally:
            self.wall_time, self.running_since = self.elapsed(), None
        if not interrupted and error is None and self.at_goal is not None:
            try:
                self.at_goal(sim)
            except KeyboardInterrupt:  # while writing it: saved as stopped, to go on from the last flush
                interrupted = True
        self.snapshot(sim, end=not interrupted and error is None)
        result = Result.from_simulation(sim, self, interrupted=interrupted, error=None if error is None else str(error))
        # Not again what was foretold (Python's own once per place forgets as soon as any module
        # sets a warnings filter).
        foretold = result.engagement_warning() if self.foretold_short else None
        for told in result.warnings():
            if told != foretold:
                warnings.warn(told, RuntimeWarning, stacklevel=callers_level())
        if error is not None:
            error.result = result
            raise error
        return result

    def _cut(self, sim, steps: int, progress: bool) -> None:
        per_snapshot = max(1, round(self.snapshot_interval / sim.dt))
        # Chunks of about a thousandth of the run: the bar moves and Ctrl-C is answered promptly.
        chunk = max(1, min(per_snapshot, steps // 1000, 20_000))
        settled = round(self.settled_at / sim.dt)
        # The bar counts the whole cut, so a resumed run starts it where the checkpoint was.
        mm_per_step = sim.dt * self.cutter.speed * 1e3
        bar = cut_bar((self.goal - settled) * mm_per_step, (sim.steps - settled) * mm_per_step, progress)
        since_snapshot = (sim.steps - settled) % per_snapshot
        done, started = 0, clock.perf_counter()
        if self.flush is not None:
            # A checkpoint at once, so that whenever the run diverges or dies the folder holds a
            # state from before it.
            self.flush(sim)
        flushed = clock.perf_counter()
        try:
            while done < steps:
                k = min(chunk, steps - done, per_snapshot - since_snapshot)
                sim.step(k)
                done += k
                since_snapshot += k
                if since_snapshot == per_snapshot:
                    self.snapshot(sim)
                    since_snapshot = 0
                # Not after the last chunk: the end's checkpoint (at_goal) and result follow at once.
                if self.flush is not None and done < steps and clock.perf_counter() - flushed >= self.flush_every:
                    self.flush(sim)
                    flushed = clock.perf_counter()
                if bar is not None:
                    rate = done / max(clock.perf_counter() - started, 1e-9)
                    # refresh=False: the bar redraws at its own pace (mininterval), not every chunk.
                    bar.set_postfix_str(f"{rate:,.0f} steps/s, {sim._engine.crack_count} cracks", refresh=False)
                    # Clamped: the advance in mm, summed in floating point, may pass the rounded total.
                    bar.update(min(k * mm_per_step, bar.total - bar.n))
        finally:
            if bar is not None:
                bar.close()
