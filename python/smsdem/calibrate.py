"""Calibration: micro parameters whose virtual lab tests meet macro targets (physics.md section 3).

The search is the PFC manual's fixed-point iteration: Young's modulus scales with the contact and
bond moduli together, the UCS with the bond strengths together, and the ratio of tensile strength to
UCS with the ratio of the bond tensile strength to its cohesion. Each trial runs the uniaxial
compression and the Brazilian test and moves every factor part of the way (the measured ratio to
the power 0.7) towards its fixed point, since the measurements are noisy; the tension factor is
kept within [0.2, 5] of the start. Every trial is recorded.
"""

from __future__ import annotations

import dataclasses
import json
import math
from dataclasses import dataclass, field
from pathlib import Path

from . import _validate as check
from .lab import brazilian, uniaxial_compression
from .materials import Rock
from .specimen import Specimen

#: Part of the way to each fixed point a trial moves (as a power of the measured ratio).
DAMPING = 0.7


@dataclass(frozen=True)
class Targets:
    """Macro properties to meet, SI units (Pa)."""

    ucs_pa: float
    tensile_strength_pa: float
    young_modulus_pa: float

    def __post_init__(self):
        check.pascals("ucs_pa", self.ucs_pa)
        check.pascals("tensile_strength_pa", self.tensile_strength_pa)
        check.pascals("young_modulus_pa", self.young_modulus_pa)

    @classmethod
    def from_toml(cls, path) -> "Targets":
        """Targets from a TOML file with keys ucs_pa, tensile_strength_pa, young_modulus_pa."""
        import tomllib

        data = tomllib.loads(Path(path).read_text())
        missing = {f.name for f in dataclasses.fields(cls)} - set(data)
        if missing:
            raise ValueError(f"{path}: missing {', '.join(sorted(missing))} (Pa)")
        return cls(**{f.name: data[f.name] for f in dataclasses.fields(cls)})


def _scaled(rock: Rock, stiffness: float, strength: float, tension: float) -> Rock:
    """`rock` with both moduli times `stiffness`, both bond strengths times `strength`, and the bond
    tensile strength further times `tension`."""
    b, c = rock.bond, rock.contact
    return dataclasses.replace(
        rock,
        contact=dataclasses.replace(c, modulus=c.modulus * stiffness),
        bond=dataclasses.replace(b, modulus=b.modulus * stiffness, tensile_strength=b.tensile_strength * strength * tension,
                                 cohesion=b.cohesion * strength),
    )


@dataclass
class Calibration:
    """The search's outcome: the best rock, what it achieved, every trial, and what was missed."""

    rock: Rock
    achieved: dict
    errors: dict
    trials: list = field(repr=False)
    message: str

    def summary(self) -> dict:
        r = self.rock
        return {
            "rock": r.name,
            "contact_modulus_pa": r.contact.modulus,
            "bond_modulus_pa": r.bond.modulus,
            "bond_tensile_strength_pa": r.bond.tensile_strength,
            "bond_cohesion_pa": r.bond.cohesion,
            "achieved": self.achieved,
            "relative_errors": self.errors,
            "trials": len(self.trials),
            "message": self.message,
        }


def _compression(rock: Rock, specimen: Specimen, platen_speed: float) -> dict:
    u = uniaxial_compression(rock, specimen=dataclasses.replace(specimen, rock=rock), platen_speed=platen_speed)
    return {"ucs_pa": u.ucs_pa, "young_modulus_pa": u.young_modulus_pa}


def _splitting(rock: Rock, disk: Specimen, platen_speed: float) -> dict:
    t = brazilian(rock, specimen=dataclasses.replace(disk, rock=rock), platen_speed=platen_speed)
    return {"tensile_strength_pa": t.tensile_strength_pa}


def _measure(rock: Rock, ucs_specimen: Specimen, disk: Specimen, platen_speed: float, executor) -> dict:
    """Both lab tests of a trial, side by side on `executor` (any concurrent.futures executor or
    a Dask client) or here one after the other."""
    jobs = [(_compression, ucs_specimen), (_splitting, disk)]
    if executor is None:
        parts = [test(rock, specimen, platen_speed) for test, specimen in jobs]
    else:
        parts = [f.result() for f in [executor.submit(test, rock, specimen, platen_speed) for test, specimen in jobs]]
    return {**parts[0], **parts[1]}


def calibrate(
    start: Rock,
    targets: Targets,
    *,
    trials: int = 20,
    tolerance: float = 0.05,
    width: float = 0.025,
    height: float = 0.05,
    diameter: float = 0.025,
    seed: int = 0,
    platen_speed: float = 0.05,
    name: str | None = None,
    record=None,
    progress: bool = True,
    executor=None,
) -> Calibration:
    """Search the moduli and bond strengths of `start` until its virtual UCS, tensile strength and
    Young's modulus are within `tolerance` (relative) of `targets`, or `trials` trials are spent.
    The specimens (`width` x `height` m, a disk of `diameter` m) are packed once with `seed`. Each
    trial is appended to `record` (a path, one JSON line per trial) when given; `executor` (a
    concurrent.futures executor or a Dask client) runs each trial's two lab tests side by side.
    Returns the best trial, with a message naming any target it misses and by how much."""
    check.in_range("tolerance", tolerance, 0.0, 1.0, "-")
    if trials < 1:
        raise ValueError(f"trials: at least 1, got {trials}")
    ucs_specimen = Specimen.rectangle(width, height, start, seed=seed)
    disk = Specimen.disk(diameter, start, seed=seed)
    wanted = dataclasses.asdict(targets)
    factors = {"stiffness": 1.0, "strength": 1.0, "tension": 1.0}
    history, best = [], None
    log = open(record, "a") if record else None
    try:
        for k in range(trials):
            rock = _scaled(start, **factors)
            got = _measure(rock, ucs_specimen, disk, platen_speed, executor)
            errors = {key: got[key] / wanted[key] - 1.0 for key in wanted}
            worst = max(abs(e) for e in errors.values())
            trial = {"trial": k, **factors, **got, "worst_relative_error": worst}
            history.append(trial)
            if log:
                log.write(json.dumps(trial) + "\n")
                log.flush()
            if progress:
                print(f"trial {k:2d}: UCS {got['ucs_pa'] / 1e6:7.2f} MPa, tensile {got['tensile_strength_pa'] / 1e6:6.3f} MPa, "
                      f"E {got['young_modulus_pa'] / 1e9:6.2f} GPa, worst error {100 * worst:5.1f} %", flush=True)
            if best is None or worst < best[0]:
                best = (worst, rock, got, errors)
            if worst <= tolerance:
                break
            # The fixed point: each macro value is taken to scale in proportion with its factor.
            factors["stiffness"] *= (wanted["young_modulus_pa"] / got["young_modulus_pa"]) ** DAMPING
            factors["strength"] *= (wanted["ucs_pa"] / got["ucs_pa"]) ** DAMPING
            ratio = (wanted["tensile_strength_pa"] / wanted["ucs_pa"]) / (got["tensile_strength_pa"] / got["ucs_pa"])
            factors["tension"] = min(max(factors["tension"] * ratio**DAMPING, 0.2), 5.0)
    finally:
        if log:
            log.close()
    worst, rock, got, errors = best
    missed = [f"{key} by {100 * e:+.1f} %" for key, e in errors.items() if abs(e) > tolerance]
    message = "all targets met" if not missed else "missed " + ", ".join(missed)
    rock = dataclasses.replace(rock, name=name or f"{start.name}, calibrated")
    return Calibration(rock=rock, achieved=got, errors=errors, trials=history, message=message)
