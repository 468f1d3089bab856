"""Quantities as people type them: SI numbers ("2e7") or a number with a unit suffix ("20MPa",
"15 mm", "1 m/s"), converted to SI. Used by the CLI and case files."""

from __future__ import annotations

import math
import re

#: For each SI unit, the suffixes accepted and their factors to it.
UNITS = {
    "Pa": {"pa": 1.0, "kpa": 1e3, "mpa": 1e6, "gpa": 1e9, "bar": 1e5},
    "m": {"m": 1.0, "cm": 1e-2, "mm": 1e-3, "um": 1e-6},
    "m/s": {"m/s": 1.0, "mm/s": 1e-3, "cm/s": 1e-2},
    "s": {"s": 1.0, "ms": 1e-3, "us": 1e-6, "min": 60.0, "h": 3600.0},
    "m^2": {"darcy": 9.869233e-13, "md": 9.869233e-16},
    "-": {},
}

_NUMBER = re.compile(r"^\s*([-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?)\s*([a-zA-Z/]*)\s*$")


def quantity(name: str, value, unit: str) -> float:
    """`value` (a number, or text such as "20MPa") in the SI `unit`; a clear ValueError naming
    `name` otherwise. Bare numbers are taken as SI."""
    if isinstance(value, (int, float)) and not isinstance(value, bool):
        v, suffix = float(value), ""
    else:
        match = _NUMBER.match(str(value))
        if match is None:
            raise ValueError(f"{name}: expected a number in {unit} or one with a unit such as {_example(unit)}, got {value!r}")
        v, suffix = float(match.group(1)), match.group(2).lower()
    if suffix:
        factors = UNITS[unit]
        if suffix not in factors:
            known = ", ".join(sorted(factors)) or "none (dimensionless)"
            raise ValueError(f"{name}: unknown unit {suffix!r} for a quantity in {unit} (known: {known}), got {value!r}")
        v *= factors[suffix]
    if not math.isfinite(v):
        raise ValueError(f"{name}: must be finite, got {value!r}")
    return v


def _example(unit: str) -> str:
    return {"Pa": "20MPa", "m": "15mm", "m/s": "1m/s", "s": "5ms", "m^2": "1e-15 or 1mD", "-": "0.5"}[unit]
