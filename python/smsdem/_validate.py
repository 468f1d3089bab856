"""Checks of user input that name the parameter and its unit. Arrays are converted here (shape,
dtype, contiguity); the core checks their values again, so no caller can build a broken case."""

from __future__ import annotations

import math

import numpy as np

from .units import UNITS, quantity

# Below this a modulus, strength or pressure in Pa is almost surely given in MPa or GPa by mistake.
_SUSPICIOUS_PA = 1e3
_EXPONENT = {"MPa": "e6", "GPa": "e9"}


def number(name: str, value, unit: str) -> float:
    """`value` as a float in `unit`: a number, or text as people type it, with a unit suffix where
    smsdem.units knows `unit` ("20MPa", "15mm"), else a bare number ("0.5")."""
    if isinstance(value, (bool, np.bool_)):
        # float(True) is 1.0: a flag where a quantity belongs is a mistake, not one unit.
        raise ValueError(f"{name}: expected a number ({unit}), got {value!r}")
    if isinstance(value, str) and unit in UNITS:
        return quantity(name, value, unit)
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise ValueError(f"{name}: expected a number ({unit}), got {value!r}") from None
    if not math.isfinite(v):
        raise ValueError(f"{name}: must be a finite number ({unit}), got {v}")
    return v


def whole(name: str, value, minimum: int = 1, what: str = "") -> int:
    """A whole number >= `minimum` (numpy integers too; not a bool, not 2.0); `what` says of what."""
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, (int, np.integer)) or value < minimum:
        raise ValueError(f"{name}: a whole number >= {minimum}{what}, got {value!r}")
    return int(value)


def item(name: str, value, items: list, what: str):
    """items[value], `value` a whole number from -len(items) (Python's negative indices: -1 the
    last) to len(items) - 1; `what` names the items."""
    n = len(items)
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, (int, np.integer)) or not -n <= value < n:
        raise ValueError(f"{name}: one of the {n} {what}, 0 to {n - 1} (or -1 for the last), got {value!r}")
    return items[int(value)]


def flag(name: str, value) -> bool:
    """A bool (numpy's too). Anything else is refused: bool("false") and bool("no") are True."""
    if not isinstance(value, (bool, np.bool_)):
        raise ValueError(f"{name}: true or false, got {value!r}")
    return bool(value)


def instance(name: str, value, kind: type, *, optional: bool = False):
    """`value` if it is a smsdem `kind` (or None, where `optional`)."""
    if not isinstance(value, kind) and not (optional and value is None):
        raise ValueError(f"{name}: expected a smsdem.{kind.__name__}{' or None' if optional else ''}, "
                         f"got {type(value).__name__}")
    return value


#: The longest length taken for a grain's radius or a cut's depth, m: either above it is a length in
#: mm given as m (a block is at most 1 m across).
_MAX_SMALL_LENGTH = 0.1


def small_length(name: str, value, what: str) -> float:
    """A positive length in m of a grain or a cut (`what`), refused above _MAX_SMALL_LENGTH."""
    v = positive(name, value, "m")
    if v > _MAX_SMALL_LENGTH:
        raise ValueError(f"{name}: {v:g} m is no {what} (at most {_MAX_SMALL_LENGTH:g} m taken); smsdem takes SI "
                         f"units ({v:g} mm is {v * 1e-3:g} m)")
    return v


def gap_within_a_grain(name: str, gap: float, diameter: float) -> float:
    """A bond gap (m) of at most the largest grain's `diameter` (m): past it a bond joins grains
    with others between them, and their list grows with the gap squared (0.3 for 0.3 mm bonds
    every pair of a block)."""
    if gap > diameter > 0:
        raise ValueError(f"{name}: {gap:g} m is more than the largest grain's diameter ({diameter:g} m); smsdem takes "
                         f"SI units ({gap:g} mm is {gap * 1e-3:g} m)")
    return gap


def positive(name: str, value, unit: str) -> float:
    v = number(name, value, unit)
    if v <= 0:
        raise ValueError(f"{name}: must be > 0 ({unit}), got {v}")
    return v


def non_negative(name: str, value, unit: str) -> float:
    v = number(name, value, unit)
    if v < 0:
        raise ValueError(f"{name}: must be >= 0 ({unit}), got {v}")
    return v


def pascals(name: str, value, *, allow_zero: bool = False, of: str = "rock", meant=("GPa", "MPa")) -> float:
    """A modulus, strength or pressure of `of` in Pa, refusing values that look like given in the
    units `meant` (the likeliest first: GPa for a modulus, MPa for a water pressure)."""
    v = non_negative(name, value, "Pa") if allow_zero else positive(name, value, "Pa")
    if 0 < v < _SUSPICIOUS_PA:
        hints = ", ".join(f"{v:g} {unit} is {v:g}{_EXPONENT[unit]}" for unit in meant)
        raise ValueError(f"{name}: {v:g} Pa is implausibly small for {of}; smsdem takes SI units ({hints})")
    return v


def confining_stresses(value) -> list[float]:
    """Biaxial confining stresses in Pa: any iterable of them, or one (a number, a 0-d array or
    text such as "2MPa", which is not to be read as a list of its characters)."""
    zero_d = isinstance(value, np.ndarray) and value.ndim == 0
    one = isinstance(value, (str, bytes)) or not hasattr(value, "__iter__") or zero_d
    return [pascals("confining", s, of="a confining stress", meant=("MPa",)) for s in ([value] if one else value)]


#: The highest water pressure taken, Pa: the deepest ocean, 11 km down, is at 110 MPa.
MAX_WATER_PRESSURE = 200e6


def water_pressure(name: str, value) -> float:
    """A gauge water pressure in Pa: 0, or from 1 kPa (less is almost surely MPa given as Pa) to
    MAX_WATER_PRESSURE (more is no sea's, and almost surely a slip of the keys)."""
    v = pascals(name, value, allow_zero=True, of="a water pressure", meant=("MPa",))
    if v > MAX_WATER_PRESSURE:
        raise ValueError(f"{name}: {v:g} Pa ({v / 1e6:g} MPa) is more than any sea's: the deepest ocean, 11 km down, is "
                         f"at 110 MPa; at most {MAX_WATER_PRESSURE / 1e6:g} MPa are taken")
    return v


#: The highest permeability taken, m^2: clean gravel's is about 1e-7 m^2, and no rock drains faster.
MAX_PERMEABILITY = 1e-7


def permeability(name: str, value) -> float:
    """An intrinsic permeability in m^2: 0 (undrained) up to MAX_PERMEABILITY; more is almost
    surely millidarcy given as m^2."""
    v = non_negative(name, value, "m^2")
    if v > MAX_PERMEABILITY:
        # A number of millidarcy is 1e-3 or more; just over the bound, a slip of the exponent.
        hint = (f"; smsdem takes SI units ({v:g} mD is {v * UNITS['m^2']['mD']:.3g} m^2, or give it as text: "
                f"\"{v:g}mD\")" if v >= 1e-3 else "")
        raise ValueError(f"{name}: {v:g} m^2 is more than any rock's permeability (clean gravel's is about "
                         f"{MAX_PERMEABILITY:g} m^2){hint}")
    return v


def density(name: str, value) -> float:
    """A particle density in kg/m^3, refusing values no rock has: under 100 is almost surely given
    in g/cm^3, over 30,000 is heavier than any mineral."""
    v = positive(name, value, "kg/m^3")
    if not 100.0 <= v <= 30_000.0:
        raise ValueError(f"{name}: {v:g} kg/m^3 is no rock's density (100 to 30,000); smsdem takes SI units "
                         f"(3.05 g/cm^3 is 3050 kg/m^3)")
    return v


def in_range(name: str, value, lo: float, hi: float, unit: str, *, lo_open: bool = False,
             hi_open: bool = True) -> float:
    v = number(name, value, unit)
    if (v <= lo if lo_open else v < lo) or (v >= hi if hi_open else v > hi):
        opening, closing = "(" if lo_open else "[", ")" if hi_open else "]"
        raise ValueError(f"{name}: must be in {opening}{lo:g}, {hi:g}{closing} ({unit}), got {v}")
    return v


def points(name: str, value, n: int | None = None) -> np.ndarray:
    """An (n, 2) float64 C-contiguous copy of `value`."""
    try:
        a = np.array(value, dtype=np.float64, copy=True, order="C")
    except (TypeError, ValueError):
        raise ValueError(f"{name}: expected an (n, 2) array of numbers") from None
    if a.ndim != 2 or a.shape[1] != 2 or (n is not None and a.shape[0] != n):
        expected = f"({n}, 2)" if n is not None else "(n, 2)"
        raise ValueError(f"{name}: expected shape {expected}, got {a.shape}")
    return a


def per_particle(name: str, value, n: int, dtype=np.float64) -> np.ndarray:
    """An (n,) C-contiguous copy of `value` with the given dtype. Flags (bool) must be bools or
    0/1: numpy makes True of any non-empty string, "no" included."""
    if dtype is bool:
        given = np.asarray(value)
        if given.dtype != bool and not (np.issubdtype(given.dtype, np.integer) and np.isin(given, (0, 1)).all()):
            raise ValueError(f"{name}: expected {n} true/false flags (a bool array, or 0 and 1), got {given.dtype} values")
    try:
        a = np.array(value, dtype=dtype, copy=True, order="C")
    except (TypeError, ValueError):
        raise ValueError(f"{name}: expected an array of {n} values") from None
    if a.shape != (n,):
        raise ValueError(f"{name}: expected shape ({n},), got {a.shape}")
    return a


def index_pairs(name: str, value) -> np.ndarray:
    """An (m, 2) int64 array of particle index pairs."""
    a = np.asarray(value)
    if a.size == 0:
        return np.zeros((0, 2), dtype=np.int64)
    if a.ndim != 2 or a.shape[1] != 2 or not np.issubdtype(a.dtype, np.integer):
        raise ValueError(f"{name}: expected an (m, 2) array of integer particle indices, got {a.dtype} {a.shape}")
    return np.ascontiguousarray(a, dtype=np.int64)
