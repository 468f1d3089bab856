"""A cutting case as a user names it (rock, water pressure, speed, scale, distance, the cutter's
depth, angles and friction), built at the paper's geometry shrunk by a scale factor, run, and
saved: what `smsdem cut`, `smsdem run` and `smsdem paper` run. Case files are TOML with the same keys (SI numbers or unit strings)."""

from __future__ import annotations

import dataclasses
import json
import tomllib
import warnings
from collections.abc import Mapping
from dataclasses import asdict, dataclass, fields
from pathlib import Path

from ._core import MAX_THREADS
from . import _validate as check
from . import backend as backends
from . import case_folder as folders
from .case_folder import CASE_FILE, CHECKPOINT, finished, same_value
from .cutting import CUTTING_DAMPING, check_depth, max_cut
from .materials import ROCKS, Rock, rock_named
from .pore_fluid import SEAWATER
from .specimen import MIN_SPAN_RADII
from .units import quantity

#: The paper's cutting case (physics.md section 4): block 300 x 120 mm, 15 mm deep cut.
PAPER_WIDTH, PAPER_HEIGHT, PAPER_DEPTH = 0.30, 0.12, 0.015
#: Cut distance of a full-scale run, m (shrunk with the scale like the block).
PAPER_DISTANCE = 0.1
#: The largest block side taken, m: the paper's block is 0.3 m wide, and 1 m holds a million grains.
MAX_BLOCK = 1.0

_UNITS = {"pressure": "Pa", "speed": "m/s", "scale": "-", "width": "m", "height": "m", "distance": "m", "depth": "m",
          "snapshot_interval": "s",
          "permeability": "m^2"}


def beside(values: dict, folder: Path) -> dict:
    """Case `values` read from a file in `folder`, a rock file they name found there."""
    rock = values.get("rock")
    if isinstance(rock, str) and Path(rock).suffix.lower() in (".json", ".toml"):
        return {**values, "rock": str(folder / rock)}
    return values


@dataclass(frozen=True)
class Case:
    """One cutting run. Each quantity takes an SI number or text with a unit, e.g. "20MPa", "3mm",
    "0.5m/s", "1mD"; the Case keeps the number, in SI.

    Parameters
    ----------
    rock : str or Rock
        A name in smsdem.materials.ROCKS ("black", "white", "paper-black", "paper-white"), or a
        rock of one's own: a smsdem.Rock, a rock file's path (.json as `smsdem calibrate` and
        Rock.save write it, or .toml) or a table of a Rock's fields; the Case keeps it as a Rock,
        and case.json holds all of it.
    pressure : float or str
        Ambient (gauge) water pressure, Pa: 0 (the default, atmospheric: `smsdem cut`'s is 20 MPa;
        a dry case must have 0: the pressure acts through the pore water) or 1 kPa to 200 MPa (less is refused as MPa typed for Pa, more as no sea's).
        At the paper's permeability the cut zone stays undrained, and its suction confines it: the
        force rises several times more with the pressure than the paper's (README, "What it finds").
    speed : float or str
        Cutting speed, m/s, from 1e-4 to 100 (the paper's 1).
    scale : float or str
        Shrinks the block (300 x 120 mm, unless `width` or `height` is given), the cutting depth
        (15 mm) and the default distance by this factor, dimensionless in (0, 1]; the particle
        sizes stay the rock's. 1 (the default; `smsdem cut`'s is 0.2) is the paper's geometry
        (1-3 hours a case on two cores), the one
        to tabulate: a reduced block, its cut a few grains deep, cracks through to its base. Every
        run's warnings say which of its numbers hold.
    width, height : float or str, optional
        The block's size, m, each at least four diameters of the rock's largest disks and at most
        MAX_BLOCK (1 m); default the paper's 300 and 120 mm times `scale` (a value equal to that
        is kept as None, the default). The block is held at its right edge and its base: a
        taller one moves the base away from the cut (at 20-30 MPa the paper's block tears from its
        base, benchmarks/RESULTS.md "The full geometry at four pressures").
    distance : float or str, optional
        How far to cut, m; default 0.1 m times `scale`.
    depth : float or str, optional
        Cutting depth, m, at most half the block's height; default the paper's 15 mm times `scale`.
    tip_angle : float
        The wedge's angle between its rake and clearance faces, degrees (the paper's 60).
    inclination : float
        The wedge's axis against the rock surface, degrees, at least half the tip angle (the
        paper's 45). The rake angle is 90 - inclination - tip_angle / 2 (15 for the paper's), the
        clearance angle inclination - tip_angle / 2 (15).
    tool_friction : float
        Coulomb friction between the cutter and the particles, dimensionless.
    damping : float, optional
        PFC local damping of the particles' motion, dimensionless in [0, 1); default
        cutting.CUTTING_DAMPING, 0.1 (a value equal to it is kept as None, the default). It takes
        part of the tool's work (at 0 MPa half to two thirds of it: the run's tool_work_shares), and so of
        the specific energy.
    seed : int
        Packing seed.
    dry : bool
        Leave out the pore fluid (the DEM alone). The paper's 0 MPa case is pressure 0 with its
        pore water (the default): a compressed pore's pressure still rises, and dilation can suck
        it down only to the cavitation floor, about -0.1 MPa gauge (physics.md section 2).
    permeability : float or str, optional
        Intrinsic permeability of the rock, m^2 (or "100mD"); default SEAWATER's, the paper's
        1e-15. It sets how fast the pore pressure drains, D = M k / mu: at the paper's the cut zone
        stays undrained while the tool passes. Above about 1e-12 m^2 each fluid update takes several
        explicit diffusion steps (reported as the run's diffusion_substeps: 2 at 1e-12, 11 at
        1e-11), each costing about a fifth of the update; a case that would need more than 1,000
        (above about 1e-9 m^2) is refused once packed: run it dry. More than 1e-7 m^2, no rock's
        (a number of millidarcy given as m^2), is refused as the case is made.
    crack_drainage : bool
        Cracks that reach the free surface fill with the water outside, at the ambient pressure
        (smsdem.PoreFluid's crack_drainage); the default leaves them as undrained as the rock.
    snapshot_interval : float or str
        Simulated time between snapshots, s.
    threads : int, optional
        Worker threads; default all cores (one for fewer than 1,300 particles, where it is faster).
    backend : str
        Where the pore-pressure passes run: "auto", "cpu" or "gpu" (smsdem.backend explains).
    """

    rock: str | Rock = "black"
    pressure: float = 0.0
    speed: float = 1.0
    scale: float = 1.0
    width: float | None = None
    height: float | None = None
    distance: float | None = None
    depth: float | None = None
    tip_angle: float = 60.0
    inclination: float = 45.0
    tool_friction: float = 0.5
    damping: float | None = None
    seed: int = 1
    dry: bool = False
    permeability: float | None = None
    crack_drainage: bool = False
    snapshot_interval: float = 5e-3
    threads: int | None = None
    backend: str = "auto"

    def __post_init__(self):
        set_ = object.__setattr__
        backends.check(self.backend)
        if not (isinstance(self.rock, str) and self.rock in ROCKS):
            # An own rock is kept whole: case.json holds it, and a resume needs no other file. A
            # preset given as its Rock is named, as it would be in a case file: one case, one folder.
            rock = rock_named(self.rock)
            set_(self, "rock", next((k for k, r in ROCKS.items() if r == rock), rock))  # == compares the names too
        for name, unit in _UNITS.items():
            value = getattr(self, name)
            if value is not None:
                set_(self, name, quantity(name, value, unit))
        set_(self, "dry", check.flag("dry", self.dry))
        check.water_pressure("pressure", self.pressure)
        check.positive("speed", self.speed, "m/s")
        check.in_range("scale", self.scale, 0.0, 1.0, "-", lo_open=True, hi_open=False)
        if self.distance is None:
            # To 12 digits: 0.1 * 0.2 is 0.020000000000000004, which case.json would show.
            set_(self, "distance", float(f"{PAPER_DISTANCE * self.scale:.12g}"))
        check.positive("distance", self.distance, "m")
        if self.depth is None:
            set_(self, "depth", self.paper_depth)
        check.small_length("depth", self.depth, "cutting depth")
        r_max = self.material.r_max
        for name, how, paper in (("height", "high", PAPER_HEIGHT), ("width", "wide", PAPER_WIDTH)):
            size = getattr(self, name)
            if size is not None and same_value(check.positive(name, size, "m"), paper * self.scale):
                # The scale's own, as if left out: the same packing, folder name and case.json.
                set_(self, name, None)
                size = None
            if size is None and paper * self.scale < MIN_SPAN_RADII * r_max:
                raise ValueError(f"scale: {self.scale:g} makes the block {paper * self.scale * 1e3:.3g} mm {how}, under "
                                 f"four diameters of the {self.rock_name} rock's largest disks; at least "
                                 f"{MIN_SPAN_RADII * r_max / paper:.3g}")
            if size is not None and size < MIN_SPAN_RADII * r_max:
                raise ValueError(f"{name}: {size * 1e3:.3g} mm is under four diameters of the {self.rock_name} rock's largest "
                                 f"disks; at least {MIN_SPAN_RADII * r_max * 1e3:.3g} mm")
            if size is not None and size > MAX_BLOCK:
                raise ValueError(f"{name}: {size:g} m is over {MAX_BLOCK:g} m, millions of grains (a size in mm given "
                                 f"as m?); at most {MAX_BLOCK:g} m")
        width, height = self.block
        check_depth("depth", self.depth, height)
        set_(self, "tool_friction", check.non_negative("tool_friction", self.tool_friction, "-"))
        if self.damping is not None:
            set_(self, "damping", check.in_range("damping", self.damping, 0.0, 1.0, "-"))
            if same_value(self.damping, CUTTING_DAMPING):
                set_(self, "damping", None)  # the default's, as if left out: one folder and case.json
        try:
            cutter = self.cutter()
        except ValueError as e:
            # Cutter's messages name its fields (cutter.tip_angle); this case's are tip_angle, ...
            raise ValueError(str(e).replace("cutter.", "")) from None
        set_(self, "tip_angle", cutter.tip_angle)
        set_(self, "inclination", cutter.inclination)
        # The block's left face is at x = 0 and the tip starts one largest radius clear of it.
        reach = max_cut(width, -r_max, self.depth, r_max)
        if self.distance > reach:
            mm = f"; smsdem takes SI units ({self.distance:g} mm is {self.distance * 1e-3:g} m)" if self.distance > MAX_BLOCK else ""
            raise ValueError(f"distance: cutting {self.distance} m would bring the tool to the fixed right edge of the "
                             f"{width:.4g} m wide block; at most about {reach:.4g} m{mm}")
        check.positive("snapshot_interval", self.snapshot_interval, "s")
        if self.permeability is not None:
            check.permeability("permeability", self.permeability)
            if self.dry:
                raise ValueError("permeability: a dry case has no pore fluid; give one or the other")
            if same_value(self.permeability, SEAWATER.permeability):
                set_(self, "permeability", None)  # the default's, as if left out: one folder and case.json, not two
        set_(self, "crack_drainage", check.flag("crack_drainage", self.crack_drainage))
        if self.dry and self.crack_drainage:
            raise ValueError("crack_drainage: a dry case has no pore fluid to fill its cracks; give one or the other")
        if self.dry and self.pressure != 0:
            raise ValueError(f"pressure: {self.pressure:g} Pa acts on the rock only through its pore water, and a dry "
                             "case has none; give pressure 0 or leave out dry")
        set_(self, "seed", check.whole("seed", self.seed, minimum=0))  # an int, not numpy's: case.json holds it
        if self.threads is not None:
            set_(self, "threads", check.whole("threads", self.threads, what=", or None for all cores"))
        if self.threads is not None and self.threads > MAX_THREADS:
            # The core refuses it too, but only once the packing starts.
            raise ValueError(f"threads: {self.threads} is more than {MAX_THREADS}: each is an operating-system thread")

    @property
    def block(self) -> tuple[float, float]:
        """The block's width and height, m: the case's own, else the paper's times the scale."""
        return (PAPER_WIDTH * self.scale if self.width is None else self.width,
                PAPER_HEIGHT * self.scale if self.height is None else self.height)

    @property
    def material(self) -> Rock:
        """The Rock this case cuts."""
        return rock_named(self.rock)

    @property
    def rock_name(self) -> str:
        """The rock's name: the preset's ("black"), or an own Rock's."""
        return self.rock if isinstance(self.rock, str) else self.rock.name

    @property
    def paper_depth(self) -> float:
        """The paper's cutting depth at this case's scale, m (the default `depth`)."""
        return float(f"{PAPER_DEPTH * self.scale:.12g}")

    @classmethod
    def from_mapping(cls, values: dict) -> "Case":
        """A case from a mapping of the field names (unknown keys are refused, naming them)."""
        if not isinstance(values, Mapping):
            raise ValueError(f"case: a table of a Case's fields, got {type(values).__name__}")
        known = {f.name for f in fields(cls)}
        unknown = sorted(set(values) - known)
        if unknown:
            raise ValueError(f"case: unknown keys {', '.join(unknown)} (known: {', '.join(sorted(known))})")
        return cls(**values)

    @classmethod
    def from_toml(cls, path, **overrides) -> "Case":
        """A case file: TOML with the field names as keys, e.g. rock = "white", pressure = "30MPa";
        `overrides` replace keys of the file. A rock file it names (rock = "mine.toml") is found
        beside it."""
        with open(path, "rb") as f:
            values = {**tomllib.load(f), **overrides}
        return cls.from_mapping(beside(values, Path(path).parent) if "rock" not in overrides else values)

    def specimen(self, progress: bool = False):
        """The block this case cuts, packed and bonded (smsdem.Specimen; seconds to minutes;
        `progress` shows the packing's stage)."""
        from .specimen import Specimen

        return Specimen.rectangle(*self.block, self.material, seed=self.seed, threads=self.threads, progress=progress)

    def fluid(self):
        """The pore water of the case: None when dry, else SEAWATER with the case's permeability
        and crack drainage."""
        if self.dry:
            return None
        k = SEAWATER.permeability if self.permeability is None else self.permeability
        return dataclasses.replace(SEAWATER, permeability=k, crack_drainage=self.crack_drainage)

    def cutter(self):
        """The wedge this case cuts with (smsdem.Cutter: depth, angles, speed, friction)."""
        from .tools import Cutter

        return Cutter.wedge(tip_angle=self.tip_angle, inclination=self.inclination, depth=self.depth, speed=self.speed,
                            friction=self.tool_friction)

    def run(self, out=None, *, progress: bool = True, resume: bool = False, overwrite: bool = False,
            checkpoint_every: float = 600.0):
        """Pack, cut and, if `out` is given, save the result folder there. Returns the Result;
        an interrupted or diverged run is saved too (its summary says which). A folder holding an
        earlier run is refused before any work unless `resume` (go on with it) or `overwrite`
        (remove its files first).

        With `out`, every `checkpoint_every` seconds of wall time the run writes out/checkpoint.npz
        and the records so far (a folder that Result.load reads), and the checkpoint again when
        the cut reaches its distance; `resume` continues from that checkpoint (or starts afresh,
        with a warning, when there is none yet) and gives the numbers the uninterrupted run would
        have given. Resumed with a longer `distance` (the case otherwise the one run there), a
        finished cut goes on from its end to the numbers a run of that distance gives."""
        from .errors import DivergenceError
        from .io import claim_folder, make_room_for_run, only_claimed, release_folder, write_json

        # Before the packing, which takes minutes.
        every = check.positive("checkpoint_every", checkpoint_every, "s")
        progress = check.flag("progress", progress)
        resume, overwrite = check.flag("resume", resume), check.flag("overwrite", overwrite)
        out = None if out is None else Path(out)
        checkpoint = None if out is None else out / CHECKPOINT
        if resume and out is not None:
            self.check_run_in(out)
        elif out is not None and (overwrite or not only_claimed(out) or self.differences(out)):
            # (A folder holding only this case's claim is a run of it killed in its packing: begun again.)
            make_room_for_run(out, "out", overwrite=overwrite, resume=", resume=True to go on with it,",
                              replace="overwrite=True")
        ended = resume and out is not None and finished(out) is not None
        claimed = out is not None and not (out / CASE_FILE).exists()
        made = claim_folder(out, "out", asdict(self)) if claimed else None
        if resume and checkpoint is not None and not checkpoint.exists():
            # Said at once: a mistyped folder is seen before the run's minutes or hours, not after.
            warnings.warn(f"no checkpoint in {out}: the run starts afresh", RuntimeWarning, stacklevel=2)
        try:
            sim = self._simulation(checkpoint if resume else None, progress)
            if resume and sim._case.goal is not None:
                # Aimed by this case's distance, not by case.json's, which a run stopped as it began
                # to cut further has left saying the longer distance beside a checkpoint short of it.
                folders.aim(self, sim, checkpoint, ended)
        except BaseException:  # the run never began (its input refused, a Ctrl-C): the folder as it was
            if claimed:
                release_folder(out, made)
            raise
        if out is not None:
            out.mkdir(parents=True, exist_ok=True)
            write_json(out / CASE_FILE, asdict(self))
            sim._case.flush = lambda s: folders.flush(self, s, out)
            sim._case.flush_every = every
            sim._case.at_goal = lambda s: folders.keep_end(s, out)
        try:
            result = sim.resume(progress=progress) if sim._case.goal is not None else sim.run(distance=self.distance, progress=progress)
        except DivergenceError as e:
            if out is not None:
                # checkpoint.npz stays the last one flushed: the state from before the bad step
                # (none where every flush failed, on a full disk).
                e.checkpoint = checkpoint if checkpoint.exists() else None
                try:
                    folders.save(self, e.result, out)
                except Exception as failed:  # a full disk, a figure: the divergence is still what to see
                    kept = f"; {e.checkpoint} holds the state from before it" if e.checkpoint else ""
                    e.add_note(f"its records could not be saved into {out} ({type(failed).__name__}: {failed}){kept}")
            raise
        if out is not None:
            try:
                folders.save(self, result, out)
            except OSError as e:  # a full disk: the last checkpoint is whole, and goes on from where it was
                raise OSError(e.errno, f"{e.strerror}: the result could not be saved into {out}; its last checkpoint "
                                       f"there is whole: make room and resume the run (Case.run(resume=True), smsdem cut "
                                       f"--resume {out})") from None
        return result

    def _simulation(self, checkpoint: Path | None, progress: bool):
        """The Simulation to run: gone on with from `checkpoint` where there is one (on this
        machine's threads and backend: the numbers do not depend on them), else packed afresh."""
        from .simulation import Simulation

        if checkpoint is not None and checkpoint.exists():
            sim = Simulation.load_checkpoint(checkpoint, backend=self.backend)
            sim._engine.set_threads(self.threads)
            return sim
        specimen = self.specimen(progress=progress)
        try:
            return Simulation(specimen, self.cutter(), fluid=self.fluid(), ambient_pressure=self.pressure,
                              damping=self.damping, snapshot_interval=self.snapshot_interval, threads=self.threads,
                              backend=self.backend)
        except ValueError as e:
            # The core names the fluid's field (too fast a drainage for the packing's time step); the case's is this.
            raise ValueError(str(e).replace("fluid.permeability:", "permeability:", 1)) from None

    @classmethod
    def from_folder(cls, out) -> "Case":
        """The case a result folder was run for (its case.json)."""
        path = Path(out) / CASE_FILE
        if not path.exists():
            raise ValueError(f"{out}: no {CASE_FILE} here; is it a folder a case was run into?")
        try:
            return cls.from_mapping(json.loads(path.read_text()))
        except ValueError as e:  # a broken file, or a case this smsdem refuses
            raise ValueError(f"{path}: not a case this smsdem reads ({e})") from None

    def differences(self, out) -> list[str]:
        """How the case run in `out` (its case.json) differs from this one, a "field X there, Y
        here" each; none where no case was run there. Where it runs (WHERE_IT_RUNS) is no
        difference: the numbers do not depend on it."""
        return folders.differences(self, out)

    def extends(self, out) -> bool:
        """Whether this case is the one run in `out` cut further: the same case but for a longer
        distance, which resuming there cuts on to (giving the numbers a run of that distance from
        the start gives)."""
        return folders.extends(self, folders.case_in(out))

    def done_in(self, out) -> bool:
        """Whether `out` holds this case run to its end: a finished summary (case_folder.finished)
        of a cut as long as this one's (its request's distance, not case.json's, which a run
        stopped as it began to cut further has left saying the longer one)."""
        return folders.done_in(self, out)

    def check_run_in(self, out) -> None:
        """Refuse to go on in `out` with another case than the one run there (its case.json): the
        run would go on with the checkpoint's case while the folder named this one. The same case
        cut further (`extends`) goes on; one cut shorter is refused, as its cut has run past it."""
        folders.check_resume(self, out)
