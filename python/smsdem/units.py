"""Quantities as people type them: SI numbers ("2e7") or a number with a unit suffix ("20MPa",
"15 mm", "1 m/s"), converted to SI: by the CLI, case files and every quantity of the API
(smsdem._validate.number).

Suffixes are SI's, case and all ("MPa", "mm", "m^2", "mD", "mPa s"; angles "deg" or "rad"). One that differs from them only in case is
taken ("kpa", "MPA"), except where the case of a leading m is the prefix: "mPa" (and "mpa") is a
millipascal and "Mm" a megametre, neither of which a user of this package means, so both are
refused, naming the spelling they were likely meant as."""

from __future__ import annotations

import math
import re

#: For each SI unit, the suffixes accepted and their factors to it.
UNITS = {
    "Pa": {"Pa": 1.0, "kPa": 1e3, "MPa": 1e6, "GPa": 1e9, "bar": 1e5},
    "m": {"m": 1.0, "cm": 1e-2, "mm": 1e-3, "um": 1e-6},
    "m/s": {"m/s": 1.0, "mm/s": 1e-3, "cm/s": 1e-2},
    "s": {"s": 1.0, "ms": 1e-3, "us": 1e-6, "min": 60.0, "h": 3600.0},
    "m^2": {"m^2": 1.0, "m2": 1.0, "D": 9.869233e-13, "darcy": 9.869233e-13, "mD": 9.869233e-16},
    "degrees": {"deg": 1.0, "degrees": 1.0, "rad": 180.0 / math.pi},
    "Pa s": {"Pa s": 1.0, "Pa.s": 1.0, "mPa s": 1e-3, "mPa.s": 1e-3, "cP": 1e-3},
    "kg/m^3": {"kg/m^3": 1.0, "kg/m3": 1.0, "g/cm^3": 1e3, "g/cm3": 1e3, "t/m^3": 1e3, "t/m3": 1e3},
    "-": {},
}

# A suffix starts with a letter or a slash and may hold a power ("m^2", "m2") and a second unit
# after a dot or a space ("Pa.s", "mPa s").
_NUMBER = re.compile(r"^\s*([-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?)\s*((?:[a-zA-Z/][a-zA-Z/^0-9]*(?:[. ][a-zA-Z]+)?)?)\s*$")


def quantity(name: str, value, unit: str) -> float:
    """`value` (a number, or text such as "20MPa") in the SI `unit`; a clear ValueError naming
    `name` otherwise. Bare numbers are taken as SI."""
    if isinstance(value, (int, float)) and not isinstance(value, bool):
        v, suffix = float(value), ""
    else:
        match = _NUMBER.match(str(value))
        if match is None:
            if not UNITS[unit]:  # dimensionless: no unit to suggest
                raise ValueError(f"{name}: expected a number (dimensionless, e.g. 0.5), got {value!r}")
            raise ValueError(f"{name}: expected a number in {unit} or one with a unit such as {_example(unit)}, got {value!r}")
        v, suffix = float(match.group(1)), match.group(2)
    if suffix:
        v *= _factor(name, value, suffix, unit)
    if not math.isfinite(v):
        raise ValueError(f"{name}: must be finite, got {value!r}")
    return v


def _factor(name: str, value, suffix: str, unit: str) -> float:
    """The factor of `suffix` to the SI `unit`: an exact spelling, or one differing only in case
    where that case does not turn milli into mega or back (module docstring)."""
    factors = UNITS[unit]
    if not factors:
        raise ValueError(f"{name}: a dimensionless number takes no unit, got {value!r}")
    if suffix in factors:
        return factors[suffix]
    canonical = {k.lower(): k for k in factors}.get(suffix.lower())
    # A leading m or M is a prefix where the rest is a unit of its own (mm, ms, MPa, mD), not in
    # min or m/s.
    prefixed = canonical is not None and canonical[0] in "mM" and canonical[1:] in factors
    if canonical is not None and (suffix[0] == canonical[0] or not prefixed):
        return factors[canonical]
    known = ", ".join(sorted(factors, key=str.lower))
    hint = f"; did you mean {canonical!r}? (m is milli, M is mega)" if canonical else ""
    raise ValueError(f"{name}: unknown unit {suffix!r} for a quantity in {unit} (known: {known}), got {value!r}{hint}")


def _example(unit: str) -> str:
    return {"Pa": "20MPa", "m": "15mm", "m/s": "1m/s", "s": "5ms", "m^2": "1e-15m^2 or 1mD", "degrees": "60deg",
            "Pa s": "1mPa s", "kg/m^3": "3050kg/m^3 or 3.05g/cm^3"}[unit]
