"""How the virtual lab tests load a specimen (the tests themselves are in `lab`): rigid platens, the
loop that loads to failure, the specimen a test is given or packs, and the checks of a test's
loading inputs, in SI units."""

from __future__ import annotations

import warnings

import numpy as np

from . import _validate as check
from .backend import callers_level
from .materials import Rock, rock_named
from .progress import StatusLine
from .specimen import LAB_DAMPING, Specimen


def what_ran(specimen: Specimen) -> dict:
    """What a lab summary says of what ran, to run the test again and to read it: the rock as
    run (its name, and every parameter as a rock file holds them, as a cut's summary does), the
    grains, the porosity (2D), the mean stress the packing locked in (Pa: it grows with the
    contact modulus, and a test's curve starts from it), the local damping every lab test runs with,
    and smsdem's version."""
    from . import __version__

    return {"rock": specimen.rock.name, "rock_parameters": specimen.rock.to_dict(), "particles": len(specimen),
            "porosity": specimen.porosity, "locked_in_stress_pa": specimen.locked_in_stress, "damping": LAB_DAMPING,
            "version": __version__}


def packing_extent(specimen: Specimen) -> dict:
    """The width and height (m) of the rectangle a specimen was packed in, and its packing's seed."""
    width, height = (specimen.outline.max(axis=0) - specimen.outline.min(axis=0)).tolist()
    return {"width_m": width, "height_m": height, "seed": specimen.seed}


#: A compression specimen fewer mean grain diameters across than this is weaker and softer in
#: this model than the paper's 25 mm one (about twenty across), on which the presets are
#: calibrated: BLACK at 12.5 x 25 mm, ten across, has its UCS and platens' E about 30 % under
#: (benchmarks/RESULTS.md, "Young's modulus between the platens and inside the specimen"); its
#: biaxial peaks are read on the same specimens.
FEW_GRAINS_ACROSS = 15


def size_warning(specimen: Specimen) -> str | None:
    """What a compression test on `specimen` says of its size where it is fewer than
    FEW_GRAINS_ACROSS mean grains across, else None."""
    width = float(np.ptp(specimen.outline[:, 0]))
    grain = 2.0 * float(np.mean(specimen.radii))
    if width >= FEW_GRAINS_ACROSS * grain:
        return None
    return (f"the specimen is {width / grain:.0f} grains across ({width * 1e3:.3g} mm of {grain * 1e3:.2f} mm grains): "
            f"one under {FEW_GRAINS_ACROSS} across is weaker and softer in this model than the paper's 25 mm one, on "
            f"which the presets are calibrated (BLACK at 12.5 mm: its UCS and E about 30 % under); compare its strength "
            f"and stiffness with lab values of the paper's size, or test the paper's")


def platens(sim, x: np.ndarray, r: np.ndarray, speed: float):
    """Two frictionless horizontal platens touching the specimen's bottom and top, closing at `speed`
    (m/s, both together). Returns (bottom, top, initial gap in m)."""
    bottom_y, top_y = (x[:, 1] - r).min(), (x[:, 1] + r).max()
    span = x[:, 0].max() - x[:, 0].min()
    left, right = x[:, 0].min() - span, x[:, 0].max() + span
    bottom = sim.add_wall([[left, bottom_y], [right, bottom_y]], velocity=(0.0, 0.5 * speed), friction=0.0)
    top = sim.add_wall([[left, top_y], [right, top_y]], velocity=(0.0, -0.5 * speed), friction=0.0)
    return bottom, top, top_y - bottom_y


def load_to_failure(sim, chunk: int, measure, stop_fraction: float, max_strain: float, progress: bool,
                     is_failure=None, unit: str = "Pa", strain_name: str = "strain"):
    """Steps `chunk` steps at a time; `measure()` gives (strain, load in `unit`, extra) after each. Stops when
    the load has fallen below `stop_fraction` of its peak with bonds broken, or the strain reached
    `max_strain`: a drop before any bond breaks is particles settling under a platen (a slowly
    loaded disk does it), not failure. With `is_failure`, a drop counts only where
    `is_failure(cracks)` says the bonds broken since the peak (Simulation.cracks rows) are the
    specimen's failure, not a local one. `unit` and `strain_name` name the load and the strain on
    the progress line. Returns the records as arrays (strain, load, extra,
    cumulative tensile and shear cracks) and whether the test stopped at the specimen's failure
    (else at max_strain)."""
    rows, peak, cracks_at_peak = [], 0.0, 0
    line = StatusLine() if progress else None
    while True:
        sim.step(chunk)
        strain, load, extra = measure()
        cracks = sim.cracks
        count = len(cracks["mode"])
        tensile = int((cracks["mode"] == "tensile").sum())
        rows.append((strain, load, extra, tensile, count - tensile))
        if load > peak:
            peak, cracks_at_peak = load, count
        if line is not None:
            line.show(f"{strain_name} {strain:.2e}  load {load:10.4g} {unit}  peak {peak:10.4g} {unit}  cracks {count}")
        dropped = count > 0 and load < stop_fraction * peak
        failed = dropped and (is_failure is None or is_failure(cracks[cracks_at_peak:]))
        if failed or strain >= max_strain:
            break
    if line is not None:
        line.end()
    return [np.array(column) for column in zip(*rows)], failed


#: What a test that reached its max_strain says (what failed, what its strength then is).
UNFAILED = ("{what} had not failed when the platens' closure reached the test's max_strain: {strength}, a lower "
            "bound of the rock's strength; load it further (a larger max_strain)")

#: A test that stopped at its max_strain with its load at least this fraction of its peak was still
#: holding it: its strength is not yet reached.
STILL_AT_PEAK = 0.99


def still_at_peak(failed: bool, load: np.ndarray) -> bool:
    """Whether a compression test's peak is a lower bound of the strength: it stopped at its
    max_strain, not failed, with the last of its `load` records within STILL_AT_PEAK of the peak
    (one stopped while softening past its peak has its strength, failed or not); no records, no
    peak to bound."""
    return not failed and len(load) > 0 and bool(load[-1] >= STILL_AT_PEAK * load.max())


def say(result, warn: bool) -> None:
    """A lab test's `result.warnings()` as RuntimeWarnings at the caller's line, where `warn`."""
    for told in result.warnings() if warn else ():
        warnings.warn(told, RuntimeWarning, stacklevel=callers_level())


def platen_keyword(platen_speed: float | None) -> dict:
    """`platen_speed` (m/s) as a keyword for a test, or none when None: the test's own default."""
    return {} if platen_speed is None else {"platen_speed": platen_speed}


#: The fastest platens the quasi-static tests take, m/s: 40 times the uniaxial and Brazilian
#: defaults and 20 times the biaxial's. At the defaults halving the speed moves the strengths by
#: under 1 % (benchmarks/rates.py); nothing shows the tests measure the rock's strength much faster,
#: and 25 typed for 25 mm/s is the likelier mistake.
MAX_PLATEN_SPEED = 1.0

#: The largest lab specimen packed, m: the paper's are 25-50 mm, and the rocks' disks fill some
#: 700,000 disks per square metre (hours of packing); above it a length is almost surely in mm given as m.
MAX_SPECIMEN_SIZE = 1.0


def specimen_for(rock: Rock | str, specimen: Specimen | None, pack) -> Specimen:
    """The specimen a test loads: `specimen` if given, which must be of `rock`, else `pack(rock)`."""
    rock = rock_named(rock)
    if specimen is None:
        return pack(rock)
    if specimen.rock != rock:
        raise ValueError(f"specimen: packed and bonded as {specimen.rock.name!r}, but the test is of {rock.name!r}; "
                         f"dataclasses.replace(specimen, rock=rock) tests its packing with this rock's micro parameters")
    return specimen


def specimen_size(name: str, value: float) -> float:
    """A lab specimen's dimension, m: positive and at most MAX_SPECIMEN_SIZE."""
    v = check.positive(name, value, "m")
    if v > MAX_SPECIMEN_SIZE:
        raise ValueError(f"{name}: {v:g} m for a lab specimen, at most {MAX_SPECIMEN_SIZE:g} m (the paper's are 25 x 50 mm "
                         f"and a 25 mm disk): is a length in mm given as m? ({v:g} mm is {v * 1e-3:g} m)")
    return v


def rectangle_packer(width: float, height: float, seed: int, threads: int | None = None):
    """What `specimen_for` packs when no specimen is given: a `width` x `height` (m) rectangle, on
    `threads` worker threads (None: the Simulation's default)."""
    return lambda rock: Specimen.rectangle(specimen_size("width", width), specimen_size("height", height), rock, seed=seed,
                                           threads=threads)


def check_loading(platen_speed: float, stop_fraction: float, max_strain: float, records: int) -> tuple[float, float, float]:
    """The platen speed (m/s), stop fraction and largest strain of a test, checked."""
    check.whole("records", records, what=" (curve points per 1 % of strain)")
    stop_fraction = check.in_range("stop_fraction", stop_fraction, 0.0, 1.0, "-")
    max_strain = check.positive("max_strain", max_strain, "-")
    return checked_platen_speed(platen_speed), stop_fraction, max_strain


def checked_platen_speed(platen_speed) -> float:
    """A platen speed, m/s: positive and at most MAX_PLATEN_SPEED."""
    v = check.positive("platen_speed", platen_speed, "m/s")
    if v > MAX_PLATEN_SPEED:
        raise ValueError(f"platen_speed: {v:g} m/s is faster than a quasi-static test takes (at most "
                         f"{MAX_PLATEN_SPEED:g} m/s; the defaults are 0.025 and 0.05); smsdem takes SI units "
                         f"({v:g} mm/s is {v * 1e-3:g} m/s)")
    return v
