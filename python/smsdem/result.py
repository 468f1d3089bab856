"""The result of a cutting run: its records as numpy arrays and what the paper reports from them
(physics.md section 5). Built by `Simulation.run`, written by `save`, read back by `Result.load`."""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from . import _validate as check
from . import analysis
from .cutting import Snapshot
from .io import json_ready
from .records import crack_columns


@dataclass(eq=False)  # its arrays have no single truth value: `==` is identity
class Result:
    """A cutting run's records (SI units, per metre of thickness).

    Attributes
    ----------
    case : dict
        The case: rock (its name), rock_parameters (all of the rock as run, the table of a rock
        file: `Rock.from_dict(result.case["rock_parameters"])` is the rock, micro parameters and
        lab values), seed (the packing's), ambient_pressure_pa, width_m, height_m, depth_m,
        speed_m_per_s, angles,
        engage_distance_m (cut distance from which the cut counts as engaged),
        cutting_theory_n_per_m (Nishimatsu's and Evans's peak force, N/m, for this tool in the dry
        rock, from its lab values: each where they hold what it takes and the tool lies inside its
        formula, theory.for_cut; None for neither), ...
    time, distance : (n,) s, m
        Simulated time and the tool's advance: records while the rock settles (at distance 0),
        then one per `record_spacing` of cut.
    tool_force : (n, 2) N/m
        Fx (> 0 opposes the tool's advance) and Fy (> 0 pulls the tool into the rock), each the mean
        over its record interval.
    cracks : structured array
        One record per broken bond: time, step, x, y, mode, i, j, nx, ny.
    radii, soft, fixed : (N,) m, bool, bool
    initial_positions : (N, 2) m
        After packing, before settling.
    bond_pairs : (m, 2) int
    snapshots : list of Snapshot
        The state after settling, every `snapshot_interval`, and at the end.
    run : dict
        particles, steps, dt_s, backend, diffusion_substeps, drained_grains (those of cracks open to the sea at
        the end; None when dry), wall_time_s, stage_times_s, energy_j_per_m, interrupted, error (the divergence
        message, or None), version.
    """

    case: dict
    time: np.ndarray
    distance: np.ndarray
    tool_force: np.ndarray
    cracks: np.ndarray
    radii: np.ndarray
    soft: np.ndarray
    fixed: np.ndarray
    initial_positions: np.ndarray
    bond_pairs: np.ndarray
    snapshots: list[Snapshot]
    run: dict
    _fragments: dict = field(init=False, repr=False)

    def __post_init__(self):
        first, last = self.snapshots[0], self.snapshots[-1]
        self._fragments = analysis.fragments(last.fragment, self.radii, self.fixed, last.positions, first.positions)

    def __repr__(self) -> str:
        # The arrays would fill a notebook's page; the numbers the run is read for instead.
        c, force = self.case, self.mean_force
        told = f"mean force {force / 1e3:.2f} kN/m" if np.isfinite(force) else "not yet engaged"
        return (f"<Result: {c.get('rock')} at {c.get('ambient_pressure_pa', 0.0) / 1e6:g} MPa, "
                f"{self.cut_distance * 1e3:.1f} mm of cut, {len(self.radii)} particles, {told}, "
                f"{len(self.cracks)} cracks, {len(self.fragment_areas)} chips>")

    @classmethod
    def from_simulation(cls, sim, case, *, interrupted: bool, error: str | None, now: bool = False) -> "Result":
        """The Result of `sim`'s cut so far; with `now`, the state at this moment ends its snapshots
        without joining the case's (for records flushed mid-run, whose chips must be those of
        their cracks, not of the last scheduled snapshot)."""
        from . import __version__

        h = case.tool.history
        snapshots = list(case.snapshots)
        if now and snapshots[-1].time != sim.time:
            snapshots.append(case.state(sim))
        return cls(
            case=dict(case.description),
            time=h["time"], distance=h["dx"],
            # The wall records the particles' force on it; the paper's Fx opposes the advance (-x)
            # and its Fy pulls the tool down into the rock (-y).
            tool_force=-np.column_stack([h["fx"], h["fy"]]),
            cracks=sim.cracks, radii=sim.radii, soft=sim.soft, fixed=sim.fixed,
            initial_positions=case.specimen.positions, bond_pairs=case.specimen.bond_pairs,
            snapshots=snapshots,
            run={
                "particles": len(sim), "steps": sim.steps, "dt_s": sim.dt, "backend": sim.backend,
                "diffusion_substeps": sim.diffusion_substeps,
                "drained_grains": None if sim.drained is None else int(sim.drained.sum()),
                "wall_time_s": case.elapsed(), "stage_times_s": sim.stage_times, "energy_j_per_m": sim.energy,
                "interrupted": interrupted, "error": error, "version": __version__,
            },
        )

    # -- forces ----------------------------------------------------------------------------------

    @property
    def engaged(self) -> np.ndarray:
        """Records of the engaged cut (the tip at least one cutting depth inside the block), (n,) bool."""
        return analysis.engaged(self.distance, self.case["engage_distance_m"])

    @property
    def mean_force(self) -> float:
        """Mean cutting force Fx over the engaged cut, N/m (nan before engagement)."""
        return analysis.mean_force(self.tool_force[:, 0], self.engaged)

    @property
    def mean_normal_force(self) -> float:
        """Mean Fy over the engaged cut, N/m (`tool_force`: > 0 pulls the tool into the rock), so
        negative where the rock pushes the tool up out of the cut, as it does in a cut
        (`mean_thrust` is -Fy)."""
        return analysis.mean_force(self.tool_force[:, 1], self.engaged)

    @property
    def mean_thrust(self) -> float:
        """Mean thrust over the engaged cut, N/m: the force pushing the tool up out of the rock,
        -Fy, what rock-cutting papers call the normal or thrust force (positive in a cut)."""
        return -self.mean_normal_force

    @property
    def peaks(self) -> np.ndarray:
        """Indices of the records at the peaks of Fx (analysis.PEAK_METHOD)."""
        return analysis.force_peaks(self.tool_force[:, 0], self.engaged)

    @property
    def mean_peak_force(self) -> float:
        """Mean of Fx at its peaks, N/m (nan without peaks)."""
        p = self.peaks
        return float(self.tool_force[p, 0].mean()) if len(p) else float("nan")

    @property
    def max_force(self) -> float:
        """The largest Fx over the engaged cut, N/m (nan before engagement): the load a pick must
        bear, which the mean of the peaks can hide when a few breakthroughs stand far above the
        rest (benchmarks/RESULTS.md, "The first touch cracks the block")."""
        e = self.engaged
        return float(self.tool_force[e, 0].max()) if e.any() else float("nan")

    @property
    def max_force_before_engagement(self) -> float:
        """The largest Fx before the cut engaged, N/m (nan without records): the tool's first
        touch of intact rock, which max_force leaves out."""
        before = ~self.engaged
        return float(self.tool_force[before, 0].max()) if before.any() else float("nan")

    # -- cracks, fragments, energy ----------------------------------------------------------------

    def crack_counts(self) -> dict[str, np.ndarray]:
        """Cumulative cracks by mode at each record: {"tensile", "shear", "total"} -> (n,) int."""
        return analysis.cumulative_cracks(self.cracks, self.time)

    @property
    def crack_distance(self) -> np.ndarray:
        """The tool's advance when each crack formed, (n_cracks,) m."""
        if not len(self.time):
            return np.zeros(len(self.cracks))
        return np.interp(self.cracks["time"], self.time, self.distance)

    @property
    def _mean_grain(self) -> float:
        """The rock's mean grain diameter, m (0 without grains)."""
        return 2.0 * float(self.radii.mean()) if len(self.radii) else 0.0

    @property
    def _surface(self) -> float:
        """The rock's top before the cut, y in m."""
        return float((self.initial_positions[:, 1] + self.radii).max())

    def startup_damage(self) -> tuple[int, float]:
        """Cracks formed before the cut engaged, and how deep below the rock's surface the deepest
        of them lies, m (nan without any): analysis.startup_damage."""
        return analysis.startup_damage(self.crack_distance, self.cracks["y"], self.case["engage_distance_m"], self._surface)

    def engaged_crack_depth(self) -> float:
        """How deep below the rock's surface the deepest crack formed in the engaged cut lies, m
        (nan without any)."""
        after = self.crack_distance >= self.case["engage_distance_m"]
        return analysis.deepest_crack(self.cracks["y"], self._surface, after)

    def reach_warning(self) -> str | None:
        """What to tell the user when the cracks reach further down than a cut's, before the cut
        engaged (the tool's first touch) or in it: more than analysis.CUT_REACH_DEPTHS cutting
        depths below the surface (then the crack counts, chips and specific energy hold rock broken
        far below the groove), or halfway down the block (then its size and fixed base shape the
        forces too); else None."""
        cracks, before = self.startup_damage()
        after, height, depth = self.engaged_crack_depth(), self.case["height_m"], self.case.get("depth_m", 0.0)
        half = 0.5 * height
        limit = min(half, analysis.CUT_REACH_DEPTHS * depth) if depth > 0 else half
        depths = (lambda d: f" ({d / depth:.1f} cutting depths)") if depth > 0 else (lambda d: "")
        told = []
        if before > limit:
            told.append(f"the tool's first touch cracked the block {before * 1e3:.1f} mm deep{depths(before)} before the cut "
                        f"engaged ({cracks} {'crack' if cracks == 1 else 'cracks'})")
        if after > limit:
            told.append(f"the engaged cut's cracks reach {after * 1e3:.1f} mm down{depths(after)}")
        if not told:
            return None
        broken = "the crack counts, chips and specific energy hold rock broken far below the groove"
        if before > half or after > half:
            why = f"more than halfway down it, towards its fixed base: the block's size shapes the forces too, and {broken}"
        else:
            why = (f"deeper than the {analysis.CUT_REACH_DEPTHS:g} cutting depths a cut's cracks reach on the paper's "
                   f"block at 0 MPa: {broken}")
        return (f"{' and '.join(told)}, in a block {height * 1e3:.1f} mm tall: {why} (benchmarks/RESULTS.md, \"The first "
                f"touch cracks the block\")")

    def peaks_warning(self) -> str | None:
        """What to tell the user when the force peaks come more often than one per grain diameter
        of advance: most are then ripples of grains, not chips breaking off, and the mean peak force
        counts them (their prominence is relative to the mean force, small where the tool mostly
        pushes rubble); else None."""
        e = self.engaged
        length = float(self.distance[e][-1] - self.distance[e][0]) if e.sum() > 1 else 0.0
        grain = self._mean_grain
        n = len(self.peaks)
        if not (length > 0 and grain > 0 and n * grain > length):
            return None
        return (f"the force has {n} peaks in {length * 1e3:.1f} mm of engaged cut, more than one per grain diameter "
                f"({grain * 1e3:.2f} mm): most are grains' ripples, not chips breaking off, and the mean peak force "
                f"counts them ({analysis.PEAK_METHOD}, {self.mean_force / 1e3:.3g} kN/m)")

    def engagement_warning(self) -> str | None:
        """A finished cut too short to engage, or engaged over less than its depth, says so
        (analysis.engagement_warning); None otherwise, and for an interrupted one, which may yet go on."""
        if self.run.get("interrupted"):
            return None
        return analysis.engagement_warning(self.cut_distance, self.case["engage_distance_m"],
                                           self.case.get("depth_m", 0.0), bool(self.engaged.any()))

    def warnings(self) -> list[str]:
        """What to know before quoting this run's numbers, one sentence each (empty when nothing):
        a finished cut too short to engage, which has no forces to average, or engaged over less
        than its cutting depth; cracks that reach further down than a cut's (reach_warning); force
        peaks closer than a grain apart (peaks_warning); a cut shallower than the rock's mean grain,
        whose forces are those of single grains scraped off."""
        told = []
        depth = self.case.get("depth_m", 0.0)
        for warning in (self.engagement_warning(), self.reach_warning(), self.peaks_warning()):
            if warning is not None:
                told.append(warning)
        grain = self._mean_grain
        if "depth_m" in self.case and depth < grain:  # a result built from arrays alone may have none
            told.append(f"the cutting depth of {depth * 1e3:.3g} mm is less than the rock's mean grain ({grain * 1e3:.3g} mm "
                        f"across): the tool scrapes single grains, and the forces are not those of a cut of the rock")
        return told

    def fragments(self) -> dict:
        """The chips at the end (analysis.fragments): main_body_label, main_body_area, and per chip
        label, particles, area (m^2), centroid (m), displacement (m, since the state after settling)
        and in_place (cracked free but not moved off), largest first."""
        return self._fragments

    @property
    def main_body_label(self) -> int:
        """Fragment label of the block the chips came off, at the end (the particles' last
        `Snapshot.fragment`; an earlier snapshot numbers its fragments otherwise, and
        `on_chips(k)` gives its chips). Where cracks cut the fixed edges apart, the main body is
        every fragment holding a fixed particle, and this the one holding the most."""
        return self._fragments["main_body_label"]

    def snapshot_index(self, *, distance: float | None = None, time: float | None = None) -> int:
        """The index into `snapshots` of the one nearest `distance` (m of cut) or `time` (s), for
        the figures' `snapshot=`: the paper's pore-pressure field at 10 mm is
        ``plot.pore_pressure(r, snapshot=r.snapshot_index(distance=0.01))``."""
        if (distance is None) == (time is None):
            raise ValueError("snapshot_index: give distance (m) or time (s)")
        if distance is not None:
            at, want = [s.distance for s in self.snapshots], check.number("distance", distance, "m")
        else:
            at, want = [s.time for s in self.snapshots], check.number("time", time, "s")
        return int(np.argmin(np.abs(np.asarray(at) - want)))

    def on_chips(self, snapshot: int = -1) -> np.ndarray:
        """Per particle, whether it is on a chip (a fragment holding no fixed particle) in the
        `snapshot`-th snapshot (the last by default), (N,) bool: ParaView's chip flag."""
        return analysis.on_chips(check.item("snapshot", snapshot, self.snapshots, "snapshots").fragment, self.fixed)

    @property
    def fragment_areas(self) -> np.ndarray:
        """Chip areas, m^2, largest first."""
        return self._fragments["area"]

    @property
    def removed_area(self) -> float:
        """Original area less the main body's, m^2 per metre: the chips' disk areas summed (not
        the difference of two sums, which rounds to a tiny negative area where there are no chips)."""
        return float(self._fragments["area"].sum())

    @property
    def cut_distance(self) -> float:
        """How far the tool advanced, m: at the last snapshot (a finished run ends with one), or
        the last force record of a run flushed between snapshots."""
        recorded = float(self.distance[-1]) if len(self.distance) else 0.0
        return max(float(self.snapshots[-1].distance), recorded)

    @property
    def tool_work(self) -> float:
        """The work the tool did on the rock over the whole cut, J/m: its force records integrated
        over its advance (analysis.tool_work)."""
        return analysis.tool_work(self.tool_force[:, 0], self.distance)

    def specific_energy(self) -> float:
        """SE = F_R L / V (the paper's Eq. 14), J/m^3: the tool's work over the whole cut
        (tool_work, F_R its mean force over the cut distance L) over the removed area."""
        return analysis.specific_energy(self.tool_work, self.removed_area)

    def specific_energy_groove(self) -> float:
        """The tool's work over the groove it swept, its depth times its advance inside the block
        (the cut distance less the start's clearance), J/m^3: a cutting head's specific energy,
        which chips broken off below the groove (a first touch that cracked the block) do not
        dilute, as they dilute the paper's."""
        depth = self.case.get("depth_m", 0.0)
        clearance = self.case.get("engage_distance_m", depth) - depth  # the tip starts this far from the block
        return analysis.specific_energy(self.tool_work, depth * max(self.cut_distance - clearance, 0.0))

    def work_shares(self) -> dict | None:
        """Where the work done on the rock went, as shares of it (analysis.work_shares of the
        run's energy ledger, run["energy_j_per_m"]): damping, friction, bond_break, pore_water,
        stored and ledger_balance, dimensionless; None for a run without a ledger. In a cut the
        work is the tool's (tool_work, within the ledger's time-step error), so the specific
        energy splits as these shares do."""
        return analysis.work_shares(self.run.get("energy_j_per_m"))

    @property
    def positions(self) -> np.ndarray:
        """Final positions, (N, 2) m."""
        return self.snapshots[-1].positions

    def summary(self) -> dict:
        """The run's numbers, JSON-ready (NaN becomes None)."""
        modes = self.cracks["mode"]
        tensile, shear = int((modes == "tensile").sum()), int((modes == "shear").sum())
        areas = self.fragment_areas
        startup = self.startup_damage()
        numbers = {
            "mean_force_n_per_m": self.mean_force,
            "mean_normal_force_n_per_m": self.mean_normal_force,
            "mean_peak_force_n_per_m": self.mean_peak_force,
            "peaks": int(len(self.peaks)),
            "max_force_n_per_m": self.max_force,
            "peak_method": analysis.PEAK_METHOD,
            "specific_energy_j_per_m3": self.specific_energy(),
            "specific_energy_groove_j_per_m3": self.specific_energy_groove(),
            "tool_work_j_per_m": self.tool_work,
            "tool_work_shares": self.work_shares(),
            "removed_area_m2": self.removed_area,
            "cracks_tensile": tensile,
            "cracks_shear": shear,
            "tensile_shear_ratio": analysis.tensile_shear_ratio(tensile, shear),
            "cracks_before_engagement": startup[0],
            "startup_crack_depth_m": startup[1],
            "engaged_crack_depth_m": self.engaged_crack_depth(),
            "max_force_before_engagement_n_per_m": self.max_force_before_engagement,
            "fragments": int(len(areas)),
            "fragment_area_median_m2": float(np.median(areas)) if len(areas) else None,
            "fragment_area_d50_m2": analysis.area_d50(areas),
            "fragments_of_one_grain": int((self._fragments["particles"] == 1).sum()),
            # Cracked free where they lie and still there (counted in removed_area_m2 too).
            "fragments_in_place": int(self._fragments["in_place"].sum()),
            "fragment_area_in_place_m2": float(areas[self._fragments["in_place"]].sum()),
            "fragment_area_mean_m2": float(areas.mean()) if len(areas) else None,
            "fragment_area_largest_m2": float(areas[0]) if len(areas) else None,
            "cut_distance_m": self.cut_distance,
        }
        out = json_ready(numbers)
        out.update(json_ready(self.run))
        out["warnings"] = self.warnings()
        out["case"] = self.case
        return out

    # -- files -----------------------------------------------------------------------------------

    def tables(self) -> dict[str, dict[str, np.ndarray]]:
        """The CSV tables `save` writes, as columns: {"force_history": {"time_s": ..., ...},
        "cracks": ..., "fragments": ...}, each named and in the units of its file (engaged, peak
        and in_place are 0/1), so `pandas.DataFrame(result.tables()["cracks"])` is cracks.csv without the file."""
        # + 0.0: the untouched tool's force is the negated empty sum, -0.0, which a file would print.
        f, c, chips = self.tool_force + 0.0, self.cracks, self.fragments()
        peak = np.zeros(len(self.time), int)
        peak[self.peaks] = 1
        return {
            "force_history": {"time_s": self.time, "distance_m": self.distance, "fx_n_per_m": f[:, 0],
                              "fy_n_per_m": f[:, 1], "engaged": self.engaged.astype(int), "peak": peak},
            "cracks": {**crack_columns(c), "distance_m": self.crack_distance},
            "fragments": {"label": chips["label"], "particles": chips["particles"], "area_m2": chips["area"],
                          "centroid_x_m": chips["centroid"][:, 0], "centroid_y_m": chips["centroid"][:, 1],
                          "displacement_m": chips["displacement"], "in_place": chips["in_place"].astype(int)},
        }

    def save(self, directory, *, figures: bool = True, snapshots: bool = True, overwrite: bool = False):
        """Write the result folder (io.save): summary.json, CSV tables, VTK snapshots with a .pvd
        collection (unless `snapshots` is False), PNG figures (unless `figures` is False) and
        result.npz (what `load` reads). Returns the folder's Path.

        A folder holding another run is refused before anything is written, as `smsdem cut` and
        Case.run refuse it; `overwrite` removes all that run's files first (its case.json and
        checkpoint.npz too, which would otherwise resume or describe that run beside this one's
        numbers). Saving this result there again (the same case, steps and wall time in its
        summary.json) keeps the folder's other files."""
        from . import io

        io.replace_other_run(Path(directory), self, check.flag("overwrite", overwrite))
        return io.save(self, directory, figures=figures, snapshots=snapshots)

    @classmethod
    def load(cls, directory) -> "Result":
        """Read a folder written by `save`."""
        from . import io

        return io.load(directory)

