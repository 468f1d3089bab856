"""Calibration: micro parameters whose virtual lab tests meet macro targets (physics.md section 3).

The search is the PFC manual's fixed-point iteration: Young's modulus scales with the contact and
bond moduli together, the UCS with the bond strengths together, and the ratio of tensile strength to
UCS with the ratio of the bond tensile strength to its cohesion. Each trial runs the uniaxial
compression and the Brazilian test and moves every factor part of the way (the measured ratio to
the power 0.7) towards its fixed point, since the measurements are noisy; the tension factor is
kept within [0.2, 5] of the start. Every trial is recorded. A test that stops at its max_strain
still at its peak gives a lower bound of the strength only: a trial holding one is never taken as
meeting the targets, ranks below every trial measured whole, and holds the levers the bound leaves
without a direction.

T/UCS does not always follow the bond tensile strength: where the bonds of the uniaxial specimen
break in tension too, lowering it weakens both tests alike, and the ratio is set by the packing's
structure (the bond gap) instead. So once the tension factor has moved, its step uses the response
measured, d ln(T/UCS) / d ln(tension), and the lever is held, and the outcome says so, when that
response is below TENSION_RESPONSE_MIN: pushing it further only spends trials.

With a friction-angle target, each trial also runs biaxial tests, and the bond friction angle phi_b
is the fourth lever: a steeper bond shear strength steepens the envelope (benchmarks/friction.py
--grid), so phi_b moves by part of the angle missed, starting from the rock's own. The friction
angle is the slope's, phi = asin((q - 1)/(q + 1)) for sigma1 = sigma_c + q sigma3 through the
biaxial peaks. The cohesion is then the one Table 2 gives, c = UCS (1 - sin phi) / (2 cos phi) from
the uniaxial strength and that phi (Table 2's c, phi and UCS obey it to four digits for both
samples); the fit's own intercept sigma_c lies above the UCS, since a bonded-particle envelope is
curved below 2 MPa, and its cohesion is recorded beside it (envelope_cohesion_pa). The cohesion has
no lever of its own: with the UCS and phi met it is met, so its target is checked, not searched.
"""

from __future__ import annotations

import concurrent.futures as cf
import dataclasses
import functools
import json
import math
import os
from dataclasses import dataclass, field
from pathlib import Path

from . import _validate as check
from .io import json_ready
from .lab import biaxial, brazilian, uniaxial_compression
from .lab_loading import checked_platen_speed, platen_keyword, specimen_size
from .strength import mohr_coulomb_cohesion, mohr_coulomb_fit
from .materials import Rock, rock_named
from .progress import StatusLine
from .specimen import Specimen
from .sweeps import as_executor
from .units import quantity

#: Part of the way to each fixed point a trial moves (as a power of the measured ratio).
DAMPING = 0.7
#: The response of ln(T/UCS) to ln(tension factor) below which the tension lever is held.
TENSION_RESPONSE_MIN = 0.2
#: The least move of ln(tension factor) between two trials that measures a response (smaller ones
#: drown in the trials' scatter of a few percent).
TENSION_MOVE_MIN = 0.05
#: The most the bond friction angle may differ, degrees, between two trials that measure the
#: tension factor's response: phi_b moves T/UCS too (benchmarks/friction.py --grid).
TENSION_PHI_B_STEADY = 1.0
#: The most a trial multiplies or divides the tension factor by.
TENSION_STEP_MAX = 2.0
#: The bond friction angles the search may try, degrees.
BOND_FRICTION_RANGE = (0.0, 60.0)
#: Brazilian disks split for each specimen compressed. A 25 mm disk of the presets holds about 330
#: grains, and its tensile strength scatters by about 40 % (the standard deviation over packings
#: 0-11, both presets; benchmarks/RESULTS.md, "How many disks measure a tensile strength"), so the
#: mean of three has a standard error near 24 %, which cannot resolve a 10 % band. A disk splits in
#: about 2 s, so four per specimen halve that error for less time than one uniaxial test takes.
DISKS_PER_SPECIMEN = 4


#: The lowest friction angle a target may ask, degrees: rocks' are 20-60 (Table 2's 29.7 and 32.2),
#: and one under it is most often given in radians (0.56 for 32 degrees).
MIN_TARGET_FRICTION_ANGLE = 5.0


@dataclass(frozen=True)
class Targets:
    """Macro properties to meet: UCS, tensile strength, Young's modulus and, optionally, the
    Mohr-Coulomb cohesion (all Pa) and friction angle (degrees)."""

    ucs_pa: float
    tensile_strength_pa: float
    young_modulus_pa: float
    cohesion_pa: float | None = None
    friction_angle_deg: float | None = None

    def __post_init__(self):
        set_ = object.__setattr__
        for name in ("ucs_pa", "tensile_strength_pa", "young_modulus_pa", "cohesion_pa"):
            if getattr(self, name) is not None:
                # A strength typed in MPa, a modulus in GPa: the likelier slip named first.
                meant = ("GPa", "MPa") if name == "young_modulus_pa" else ("MPa",)
                set_(self, name, check.pascals(name, getattr(self, name), meant=meant))
        if self.tensile_strength_pa is not None and self.ucs_pa is not None and self.tensile_strength_pa >= self.ucs_pa:
            # Rocks are 5 to 20 times weaker in tension: the two given the other way round.
            raise ValueError(f"tensile_strength_pa: {self.tensile_strength_pa:g} Pa is not below the UCS "
                             f"({self.ucs_pa:g} Pa); are the two swapped?")
        if self.friction_angle_deg is not None:
            phi = check.in_range("friction_angle_deg", self.friction_angle_deg, 0.0, 90.0, "degrees")
            if phi < MIN_TARGET_FRICTION_ANGLE:
                raise ValueError(f"friction_angle_deg: {phi:g} degrees is below any rock's (at least "
                                 f"{MIN_TARGET_FRICTION_ANGLE:g} taken); angles are in degrees, not radians")
            set_(self, "friction_angle_deg", phi)

    def wanted(self) -> dict:
        """The targets given, by name."""
        return {k: v for k, v in dataclasses.asdict(self).items() if v is not None}

    def relative_errors(self, got: dict) -> dict:
        """How far lab values `got` (as lab_values or a calibration trial gives them, keys such as
        ucs_pa) lie from each target given: got / target - 1, dimensionless (+0.1: 10 % above);
        infinite for a value that could not be measured (NaN). A rock's own lab data against a
        model's: `targets.relative_errors(lab_values(rock))`."""
        missing = [k for k in self.wanted() if k not in got]
        if missing:
            raise ValueError(f"got: no {', '.join(missing)} among the values given ({', '.join(got) or 'none'}); "
                             f"lab_values measures them (an envelope's with confining stresses)")
        return {key: _relative_error(got[key], wanted) for key, wanted in self.wanted().items()}

    @classmethod
    def from_toml(cls, path) -> "Targets":
        """Targets from a TOML file with keys ucs_pa, tensile_strength_pa, young_modulus_pa and
        optionally cohesion_pa (each in Pa, or with a unit as a case file takes them: "33.73MPa"),
        friction_angle_deg."""
        import tomllib

        data = tomllib.loads(Path(path).read_text())
        fields = dataclasses.fields(cls)
        missing = {f.name for f in fields if f.default is dataclasses.MISSING} - set(data)
        if missing:
            raise ValueError(f"{path}: missing {', '.join(sorted(missing))} (Pa)")
        unknown = set(data) - {f.name for f in fields}
        if unknown:
            raise ValueError(f"{path}: unknown keys {', '.join(sorted(unknown))}; "
                             f"the targets are {', '.join(f.name for f in fields)}")
        return cls(**{k: quantity(k, v, "Pa") if k.endswith("_pa") else v for k, v in data.items()})


def _scaled(rock: Rock, stiffness: float, strength: float, tension: float, bond_friction_angle: float | None = None) -> Rock:
    """`rock` with both moduli times `stiffness`, both bond strengths times `strength`, the bond
    tensile strength further times `tension`, and the bond friction angle set to
    `bond_friction_angle` (degrees) when given."""
    b, c = rock.bond, rock.contact
    phi_b = b.friction_angle if bond_friction_angle is None else bond_friction_angle
    return dataclasses.replace(
        rock,
        macro={},  # not measured yet: the start's values are not this rock's
        contact=dataclasses.replace(c, modulus=c.modulus * stiffness),
        bond=dataclasses.replace(b, modulus=b.modulus * stiffness, tensile_strength=b.tensile_strength * strength * tension,
                                 cohesion=b.cohesion * strength, friction_angle=phi_b),
    )


@dataclass
class Calibration:
    """The search's outcome: the best rock, what it achieved (the mean over the search's packings:
    another packing's scatters about it), every trial, which was the best, what was missed, and
    the search's setup (the start rock, the targets, the specimens and their seeds)."""

    rock: Rock
    achieved: dict
    errors: dict
    trials: list = field(repr=False)
    message: str
    best_trial: int = 0
    setup: dict = field(default_factory=dict)

    def summary(self) -> dict:
        """The calibration's numbers as `smsdem calibrate` writes them to summary.json, JSON-ready."""
        r = self.rock
        return json_ready({
            "rock": r.name,
            "contact_modulus_pa": r.contact.modulus,
            "bond_modulus_pa": r.bond.modulus,
            "bond_tensile_strength_pa": r.bond.tensile_strength,
            "bond_cohesion_pa": r.bond.cohesion,
            "bond_friction_angle_deg": r.bond.friction_angle,
            "achieved": self.achieved,
            "relative_errors": self.errors,
            "trials": len(self.trials),
            "best_trial": self.best_trial,
            "message": self.message,
            **self.setup,
        })


# Each test gives its values and, under "bounded", the names of those it only bounds: it stopped at
# its max_strain still at its peak (a UCS or tensile strength is then a lower bound of the rock's;
# an envelope through such a peak is off in a direction unknown).
def _compression(rock: Rock, specimen: Specimen, platen_speed: float | None) -> dict:
    u = uniaxial_compression(rock, specimen=dataclasses.replace(specimen, rock=rock), **platen_keyword(platen_speed),
                             warn=False)
    return {"ucs_pa": u.ucs_pa, "young_modulus_pa": u.young_modulus_pa,
            "bounded": ["ucs_pa"] if u.strength_is_lower_bound else []}


def _splitting(rock: Rock, disk: Specimen, platen_speed: float | None) -> dict:
    t = brazilian(rock, specimen=dataclasses.replace(disk, rock=rock), **platen_keyword(platen_speed), warn=False)
    return {"tensile_strength_pa": t.tensile_strength_pa,
            "bounded": ["tensile_strength_pa"] if t.strength_is_lower_bound else []}


def _peaks(rock: Rock, specimen: Specimen, platen_speed: float | None, confining=()) -> dict:
    b = biaxial(rock, confining, specimen=dataclasses.replace(specimen, rock=rock), **platen_keyword(platen_speed),
                warn=False)
    return {"peak_stress_pa": b.peak_stress_pa, "bounded": ["friction_angle_deg"] if b.lower_bound_confining_pa else []}


#: The values of each lab test that a trial averages over its specimens.
_AVERAGED = ("ucs_pa", "young_modulus_pa", "tensile_strength_pa")
#: The values a trial's tests may only bound (_measure's bounded), in the order it names them.
_BOUNDED = ("ucs_pa", "tensile_strength_pa", "friction_angle_deg", "cohesion_pa", "envelope_cohesion_pa")
#: What a calibrated rock keeps of its trial's values as its Rock.macro.
MACRO = (*_AVERAGED, "friction_angle_deg", "cohesion_pa", "envelope_cohesion_pa")


def _measure(rock: Rock, specimens, disks, platen_speed: float | None, confining, executor, status=None) -> dict:
    """A trial's lab tests on every specimen and disk (the biaxial ones only at `confining`, when
    given), side by side on `executor` (any concurrent.futures executor or a Dask client) or on
    threads here, one a core. The UCS, E and tensile strength are the means over the specimens, as
    a lab's are; the envelope is one Mohr-Coulomb fit through every specimen's peaks (the slope and
    intercept of the mean peaks), NaN when none fits. A `status` (progress.StatusLine) counts the
    tests as they end, in order. bounded names the values its tests only bound, in the order of
    _BOUNDED: a test of the mean stopped at its max_strain still at its peak (ucs_pa and
    tensile_strength_pa are then lower bounds), and the envelope's values through such a peak or
    UCS, off in a direction unknown."""
    jobs = [(_compression, s) for s in specimens] + [(_splitting, d) for d in disks]
    # One job a biaxial test, the longest of a trial's, so that side by side they share out evenly;
    # in the order (specimen, stress) the envelope's fit reads their peaks in.
    jobs += [(functools.partial(_peaks, confining=(c,)), s) for s in specimens for c in confining]
    own = executor is None
    if own:
        # Threads: the presets' lab specimens (844 disks) are stepped on one core's worker each, with
        # the GIL released (the core's pool::SERIAL_BELOW), so the cores share the tests out.
        executor = cf.ThreadPoolExecutor(min(len(jobs), os.cpu_count() or 1))
    try:
        futures = [executor.submit(test, rock, specimen, platen_speed) for test, specimen in jobs]
        parts = []
        for f in futures:
            parts.append(f.result())
            if status is not None:
                status.show(f"lab tests of {rock.name}: {len(parts)} of {len(jobs)} done")
    finally:
        if own:
            # Stopped (Ctrl-C), the tests not started are dropped; those running end with their test.
            executor.shutdown(cancel_futures=True)
        if status is not None:
            status.end()
    got = {}
    for key in _AVERAGED:
        each = [part[key] for part in parts if key in part]
        got[key] = sum(each) / len(each)
        if len(each) > 1:  # (the tensile strength's are the Brazilian disks', the others' the specimens')
            got[f"{key}_by_{'disk' if key == 'tensile_strength_pa' else 'specimen'}"] = each
    if confining:
        peaks = [p for part in parts if "peak_stress_pa" in part for p in part["peak_stress_pa"]]
        try:
            fit = mohr_coulomb_fit(list(confining) * len(specimens), peaks)
            got["friction_angle_deg"], got["envelope_cohesion_pa"] = fit.friction_angle_deg, fit.cohesion_pa
        except ValueError:
            got["friction_angle_deg"] = got["envelope_cohesion_pa"] = math.nan
        # Table 2's cohesion: the line of slope phi through the uniaxial strength.
        got["cohesion_pa"] = mohr_coulomb_cohesion(got["ucs_pa"], got["friction_angle_deg"])
    bounded = {key for part in parts for key in part.get("bounded", ())}
    if confining and bounded & {"ucs_pa", "friction_angle_deg"}:
        bounded.add("cohesion_pa")  # Table 2's, through the UCS with the envelope's slope
    if "friction_angle_deg" in bounded:
        bounded.add("envelope_cohesion_pa")
    got["bounded"] = [key for key in _BOUNDED if key in bounded]
    return got


def lab_values(rock: Rock | str, *, seeds=(0, 1, 2), disk_seeds=None, width: float = 0.025, height: float = 0.05,
               diameter: float = 0.025, confining=(2e6, 5e6, 8e6, 10e6), platen_speed: float | None = None,
               executor=None, progress: bool = False) -> dict:
    """The macro values of `rock` as a calibration trial measures them, on specimens (`width` x
    `height` m) packed with each of `seeds` and disks (of `diameter` m; the paper's sizes by default)
    packed with each of `disk_seeds` (by default DISKS_PER_SPECIMEN per specimen, the seeds from the
    first of `seeds` on: 0 to 11): the mean UCS, Young's modulus and tensile strength (Pa), and the
    envelope through every specimen's biaxial peaks at `confining` (Pa; the paper's 2, 5, 8, 10 MPa by
    default): friction_angle_deg, cohesion_pa (Table 2's kind) and envelope_cohesion_pa. The tests
    run side by side, on threads here (one a core) or on `executor` (a process pool that forks its
    workers is refused, see smsdem.sweeps.as_executor). `rock` is a Rock, a name in
    smsdem.materials.ROCKS or a rock file (materials.rock_named); `progress` counts the tests on stderr as they end (minutes at the
    paper's sizes). The platens close at `platen_speed` (m/s), by default each test's own, as in
    `calibrate`."""
    rock = rock_named(rock)
    progress = check.flag("progress", progress)
    platen_speed = None if platen_speed is None else checked_platen_speed(platen_speed)
    executor = None if executor is None else as_executor(executor)
    confining = check.confining_stresses(confining)
    seeds = list(seeds)
    if disk_seeds is None:
        disk_seeds = range(seeds[0], seeds[0] + DISKS_PER_SPECIMEN * len(seeds))
    specimens = [Specimen.rectangle(width, height, rock, seed=k) for k in seeds]
    disks = [Specimen.disk(diameter, rock, seed=k) for k in disk_seeds]
    return _measure(rock, specimens, disks, platen_speed, tuple(confining), executor, StatusLine() if progress else None)


def _relative_error(got: float | None, wanted: float) -> float:
    """got / wanted - 1, infinite for a value that could not be measured (NaN; None, as a trial's
    JSON line holds it)."""
    return math.inf if got is None or math.isnan(got) else got / wanted - 1.0


def _describe(k: int, got: dict) -> str:
    line = (f"trial {k:2d}: UCS {got['ucs_pa'] / 1e6:7.2f} MPa, tensile {got['tensile_strength_pa'] / 1e6:6.3f} MPa, "
            f"E {got['young_modulus_pa'] / 1e9:6.2f} GPa")
    if "friction_angle_deg" in got:
        line += f", c {got['cohesion_pa'] / 1e6:6.2f} MPa, phi {got['friction_angle_deg']:5.1f} deg"
    if _bounded(got):
        line += f" (only bounded: {', '.join(_bounded(got))})"
    return line


def _bounded(got: dict) -> list[str]:
    """The values of a trial its tests only bound (_measure's bounded; none from a stand-in)."""
    return got.get("bounded", [])


def calibrate(
    start: Rock | str,
    targets: Targets,
    *,
    trials: int = 20,
    tolerance: float = 0.05,
    width: float = 0.025,
    height: float = 0.05,
    diameter: float = 0.025,
    confining=(2e6, 10e6),
    seed: int = 0,
    specimens: int = 1,
    disks: int | None = None,
    platen_speed: float | None = None,
    name: str | None = None,
    record=None,
    progress: bool = True,
    executor=None,
) -> Calibration:
    """Search the moduli, bond strengths and (with a friction-angle target) the bond friction angle
    of `start` (a Rock, a name in smsdem.materials.ROCKS or a rock file, materials.rock_named) until its virtual UCS, tensile
    strength, Young's modulus and the targets' cohesion and
    friction angle, when given, are within `tolerance` (relative) of `targets`, or `trials` trials
    are spent; the rest of `start` (its density, grain sizes, porosity, share of soft bonds) is
    kept. The specimens (`width` x `height` m) are packed once, as many as `specimens`, with
    seeds `seed`, `seed` + 1, ..., and the Brazilian disks (of `diameter` m) likewise, as many as
    `disks` (DISKS_PER_SPECIMEN per specimen by default: one disk's tensile strength scatters by
    about 40 %); every trial averages over them (one packing's strength can be a quarter off
    another's); the envelope comes from biaxial
    tests at `confining` (Pa; two stresses fix it) when a cohesion or friction angle is targeted.
    The platens close at `platen_speed` (m/s), by default each test's own (slow enough that halving
    it moves the strength by less than 3 %). Each trial is appended to `record` (a path, one JSON line
    per trial) when given. Each trial's lab tests run side by side, on threads here (one a core) or
    on `executor` (a concurrent.futures executor or a Dask client). Returns the best trial, with a
    message naming any target it misses and by how much."""
    start = rock_named(start)
    tolerance = check.in_range("tolerance", tolerance, 0.0, 1.0, "-")
    trials = check.whole("trials", trials, what=" of trials to spend")
    seed = check.whole("seed", seed, minimum=0, what=" (the first packing's)")
    width, height, diameter = (specimen_size(k, v) for k, v in (("width", width), ("height", height), ("diameter", diameter)))
    platen_speed = None if platen_speed is None else checked_platen_speed(platen_speed)
    wanted = targets.wanted()
    envelope = "cohesion_pa" in wanted or "friction_angle_deg" in wanted
    if envelope:
        confining = check.confining_stresses(confining)
        if len(set(confining)) < 2:
            raise ValueError(f"confining: a cohesion or friction-angle target needs biaxial tests at two or more "
                             f"different confining stresses (Pa), got {confining}")
    factors = {"stiffness": 1.0, "strength": 1.0, "tension": 1.0}
    if "friction_angle_deg" in wanted:
        factors["bond_friction_angle"] = start.bond.friction_angle
    specimens = check.whole("specimens", specimens, what=" of packings to average over")
    disks = DISKS_PER_SPECIMEN * specimens if disks is None else disks
    disks = check.whole("disks", disks, what=" of Brazilian disks to average over")
    executor = None if executor is None else as_executor(executor)
    rectangles = [Specimen.rectangle(width, height, start, seed=seed + k) for k in range(specimens)]
    disks = [Specimen.disk(diameter, start, seed=seed + k) for k in range(disks)]
    setup = {"start": start.name, "targets": wanted, "tolerance": tolerance, "width_m": width, "height_m": height,
             "diameter_m": diameter, "seeds": [seed + k for k in range(specimens)],
             "disk_seeds": [seed + k for k in range(len(disks))], "confining_pa": confining if envelope else [],
             "platen_speed_m_per_s": platen_speed}
    history, best, stalled = [], None, False
    if record:
        Path(record).parent.mkdir(parents=True, exist_ok=True)  # only now: refused input leaves no folder
    log = open(record, "a") if record else None
    try:
        for k in range(trials):
            rock = _scaled(start, **factors)
            got = _measure(rock, rectangles, disks, platen_speed, confining if envelope else (), executor,
                           StatusLine() if progress else None)
            errors = targets.relative_errors(got)
            worst = max(abs(e) for e in errors.values())
            trial = {"trial": k, **factors, **got, "worst_relative_error": worst}
            history.append(trial)
            if log:
                log.write(json.dumps(json_ready(trial), allow_nan=False) + "\n")  # a NaN or inf: null
                log.flush()
            if progress:
                print(f"{_describe(k, got)}, worst error {100 * worst:5.1f} %", flush=True)
            # A trial with a value only bounded is neither met nor better than one measured whole.
            rank = (bool(_bounded(got)), worst)
            if best is None or rank < (bool(_bounded(best[2])), best[0]):
                best = (worst, rock, got, errors, k)
            if worst <= tolerance and not _bounded(got):
                break
            before = dict(factors)
            _step(factors, history, wanted)
            if factors == before:  # every lever held: the next trial would be this one again
                stalled = True
                break
    finally:
        if log:
            log.close()
    worst, rock, got, errors, best_trial = best
    missed = [f"{key} by {100 * e:+.1f} %" for key, e in errors.items() if abs(e) > tolerance]
    message = "all targets met" if not missed else "missed " + ", ".join(missed)
    if _bounded(got):
        bounds = _bounded(got)
        message = ("targets not known to be met" if not missed else message) + (
            f"; trial {best_trial}'s {', '.join(bounds)} {'is' if len(bounds) == 1 else 'are'} only bounded: some of its "
            f"tests stopped at their max_strain still at their peak (a UCS or tensile strength is then a lower bound, "
            f"an envelope through such a peak off in a direction unknown): the rock's failure strain lies beyond the "
            f"tests', as where its moduli are far below the target's")
    if stalled:
        message += (f"; the search stopped at trial {len(history) - 1}: every lever was held (a value only bounded "
                    f"says nothing of which way to move it), and the next trial would have repeated it")
    response = tension_response(history)
    if missed and response is not None and response < TENSION_RESPONSE_MIN:
        message += (f"; the tension factor was held at {factors['tension']:.3g}: T/UCS responds to it by only {response:.2f} "
                    f"(d ln(T/UCS) / d ln(bond tensile strength)), so the bond tensile strength does not set T/UCS here; "
                    f"the packing's structure does: the bond gap (Rock.bond_gap, m; a wider one raises UCS/T)")
    if missed and best_trial == 0 and len(history) > 1 and not stalled:
        worsts = ", ".join(f"{100 * t['worst_relative_error']:.0f}" for t in history)
        message += (f"; no trial improved on the start (worst errors {worsts} %), which is returned: the lab values "
                    f"did not follow the levers, as where one packing's scatter (specimens, disks) outweighs their "
                    f"steps or the specimens are too few grains across; more specimens and disks, or larger ones")
    macro = {k: v for k, v in got.items() if k in MACRO}
    rock = dataclasses.replace(rock, name=name or f"{start.name}, calibrated", macro=macro)
    return Calibration(rock=rock, achieved=got, errors=errors, trials=history, message=message, best_trial=best_trial,
                       setup=setup)


def _t_over_ucs(values: dict) -> float:
    return values["tensile_strength_pa"] / values["ucs_pa"]


def _ratio_measured(trial: dict) -> bool:
    """Whether a trial measured T/UCS: neither is only bounded (a bound of either leaves it unknown)."""
    return not {"ucs_pa", "tensile_strength_pa"} & set(_bounded(trial))


def tension_response(history: list[dict]) -> float | None:
    """d ln(T/UCS) / d ln(tension factor) between the last trial of `history` and the latest one
    before it whose tension factor differs by at least TENSION_MOVE_MIN in its logarithm and whose
    bond friction angle (when searched) by at most TENSION_PHI_B_STEADY; None before there are two
    such trials. A trial whose T or UCS is only bounded (_measure's bounded) measures no response."""
    last = history[-1]
    if not _ratio_measured(last):
        return None
    for earlier in filter(_ratio_measured, reversed(history[:-1])):
        moved = math.log(last["tension"] / earlier["tension"])
        steady = abs(last.get("bond_friction_angle", 0.0) - earlier.get("bond_friction_angle", 0.0)) <= TENSION_PHI_B_STEADY
        if abs(moved) >= TENSION_MOVE_MIN and steady:
            return math.log(_t_over_ucs(last) / _t_over_ucs(earlier)) / moved
    return None


def _step(factors: dict, history: list[dict], wanted: dict) -> None:
    """Move each lever of `factors` part of the way to its fixed point from the last trial of
    `history`, in place: E and the UCS are taken to scale in proportion with their factors, T/UCS
    with the tension factor to the power of its measured response (1 until measured; the lever
    held below TENSION_RESPONSE_MIN), and phi to follow phi_b one to one. Where a value is only
    bounded (_measure's bounded), it may lie on either side of the target: the strength lever is
    held where the UCS's lower bound lies below it, the tension lever where T or the UCS is
    bounded, phi_b where the friction angle is."""
    got = history[-1]
    bounded = _bounded(got)
    factors["stiffness"] *= (wanted["young_modulus_pa"] / got["young_modulus_pa"]) ** DAMPING
    if "ucs_pa" not in bounded or got["ucs_pa"] > wanted["ucs_pa"]:
        factors["strength"] *= (wanted["ucs_pa"] / got["ucs_pa"]) ** DAMPING
    response = tension_response(history)
    if _ratio_measured(got) and (response is None or response >= TENSION_RESPONSE_MIN):
        move = (_t_over_ucs(wanted) / _t_over_ucs(got)) ** (DAMPING / (response or 1.0))
        move = min(max(move, 1.0 / TENSION_STEP_MAX), TENSION_STEP_MAX)
        factors["tension"] = min(max(factors["tension"] * move, 0.2), 5.0)
    if "bond_friction_angle" in factors and not math.isnan(got["friction_angle_deg"]) and "friction_angle_deg" not in bounded:
        lo, hi = BOND_FRICTION_RANGE
        moved = factors["bond_friction_angle"] + DAMPING * (wanted["friction_angle_deg"] - got["friction_angle_deg"])
        factors["bond_friction_angle"] = min(max(moved, lo), hi)
