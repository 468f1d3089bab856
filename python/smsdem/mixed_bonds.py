"""The mixed-bond model's bonds: which particle pairs are bonded, and which of those bonds are soft
(physics.md section 1): a soft bond carries both strengths times the soft factor."""

from __future__ import annotations

import numpy as np

from . import _core
from . import _validate as check
from .materials import ParallelBond


#: Pairs within this fraction of the smallest radius of touching count as touching: a lattice's
#: neighbours, |d| = R_i + R_j exactly, fall either side of it by rounding, and a bond gap of 0
#: bonded a third of them.
TOUCHING = 1e-9


def within_gap(x: np.ndarray, r: np.ndarray, gap: float) -> np.ndarray:
    """Every pair (i < j) whose surface gap is below `gap` (m), or which touches. (m, 2) int."""
    return _core.pairs_within(x, r, gap + TOUCHING * float(np.min(r)) if len(r) else gap)  # (none: the core names it)


def bond_pairs(x: np.ndarray, r: np.ndarray, bond: ParallelBond | None, pairs, gap) -> np.ndarray:
    """The pairs to bond: `pairs` as given, or every pair whose surface gap (m) is below `gap`."""
    if pairs is not None and gap is not None:
        raise ValueError("bond_pairs, bond_gap: give one or the other, not both")
    if gap is not None:
        gap = check.non_negative("bond_gap", gap, "m")
        check.gap_within_a_grain("bond_gap", gap, 2.0 * float(np.max(r)) if len(r) else 0.0)
        found = within_gap(x, r, gap)
    elif pairs is not None:
        found = check.index_pairs("bond_pairs", pairs)
    elif bond is not None:
        raise ValueError("bond: a ParallelBond was given but no bonds asked for; pass bond_pairs or bond_gap")
    else:
        found = np.zeros((0, 2), dtype=np.int64)
    if len(found) and bond is None:
        raise ValueError("bond: bonds were asked for (bond_pairs or bond_gap) but no ParallelBond was given")
    return found


def soft_bonds(pairs: np.ndarray, soft: np.ndarray, rule: str) -> np.ndarray:
    """Which bonds are soft: "either" end soft (physics.md's reading of the paper) or "both" ends."""
    if rule not in ("either", "both"):
        raise ValueError(f'soft_rule: "either" or "both", got {rule!r}')
    # "clip": a pair pointing past the particles is refused by the core, naming it.
    ends = soft.take(pairs, mode="clip")
    return ends.any(axis=1) if rule == "either" else ends.all(axis=1)


def engine_arguments(pairs: np.ndarray, bond: ParallelBond | None, soft: np.ndarray, factor: float, rule: str) -> dict:
    """The core engine's bond keywords: the pairs with each one's strengths (Pa), and the bond law.
    `factor` is the soft bonds' strength factor, dimensionless, in (0, 1]."""
    kwargs = {}
    if len(pairs):
        scale = np.where(soft_bonds(pairs, soft, rule), factor, 1.0)
        kwargs.update(bond_pairs=pairs, bond_tensile=bond.tensile_strength * scale, bond_cohesion=bond.cohesion * scale)
    if bond is not None:
        kwargs.update(
            bond_modulus=bond.modulus,
            bond_stiffness_ratio=bond.stiffness_ratio,
            bond_radius_multiplier=bond.radius_multiplier,
            bond_moment_factor=bond.moment_factor,
            bond_tan_friction=bond.tan_friction,
        )
    return kwargs
