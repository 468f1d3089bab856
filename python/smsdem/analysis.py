"""What a cutting run reports (physics.md section 5), as small pure functions of its records.

Forces and works are per metre of thickness (N/m, J/m), areas per metre (m^2), specific energies
per volume (J/m^3); lengths and radii in m.
"""

from __future__ import annotations

import numpy as np

from . import _core

#: A local maximum of Fx counts as a force peak (a chip breaking off) when it stands at least this
#: fraction of the mean cutting force above the troughs on either side (scipy's "prominence").
PEAK_PROMINENCE = 0.5

PEAK_METHOD = (f"scipy.signal.find_peaks on the engaged Fx records with prominence >= {PEAK_PROMINENCE} "
               f"times the mean cutting force")


def engaged(distance: np.ndarray, engage_distance: float) -> np.ndarray:
    """Records of the engaged cut: where the tool has advanced at least `engage_distance` (m), the
    distance at which its tip is one cutting depth inside the block. (n,) bool."""
    return np.asarray(distance) >= engage_distance


def engagement_warning(cut: float, engage: float, depth: float, reached: bool) -> str | None:
    """What to know of a cut of `cut` m that engages at `engage` m of advance, `depth` m deep:
    not `reached` (no record of the engaged cut), it has no forces to average; engaged over less
    than its depth, its means are of a moment of one chip's cycle (a chip forms over about a
    cutting depth of advance); else None. Said before a cut (of the distance planned) and after it
    (in its result's warnings), alike."""
    if not reached:
        return (f"no forces to average: the cut engages (the tool in the rock to its full depth) at {engage * 1e3:.2f} "
                f"mm of advance and this run cuts {cut * 1e3:.2f} mm; cut further")
    if cut - engage < depth:
        return (f"the forces are averaged over {(cut - engage) * 1e3:.2f} mm of engaged cut (from {engage * 1e3:.2f} mm "
                f"of advance), less than the cutting depth of {depth * 1e3:.2f} mm: the means are of a moment of one "
                f"chip's cycle, not of the cut; cut further")
    return None


def mean_force(force: np.ndarray, mask: np.ndarray) -> float:
    """Mean of a force history `force` (N/m; Fx or Fy) over the records in `mask`; nan if there are none."""
    return float(np.mean(force[mask])) if np.any(mask) else float("nan")


def force_peaks(fx: np.ndarray, mask: np.ndarray, prominence: float = PEAK_PROMINENCE) -> np.ndarray:
    """Indices into `fx` of its peaks within the records in `mask` (a contiguous stretch): local
    maxima standing at least `prominence` times the mean force there above their surroundings."""
    from scipy.signal import find_peaks

    where = np.flatnonzero(mask)
    if len(where) < 3:
        return np.zeros(0, dtype=np.int64)
    f = fx[where]
    threshold = prominence * abs(float(f.mean()))
    if threshold == 0.0:
        return np.zeros(0, dtype=np.int64)
    peaks, _ = find_peaks(f, prominence=threshold)
    return where[peaks].astype(np.int64)


#: Cracks reaching further below the surface than this many cutting depths are not a cut's damage:
#: on the paper's block at 0 MPa the deepest crack of each 10 mm of cut lies 1.1-2.7 depths down
#: (benchmarks/crack-reach.json), where a reduced block cracks through to its base (7-8 depths).
CUT_REACH_DEPTHS = 3.0


def deepest_crack(crack_y: np.ndarray, surface: float, which: np.ndarray) -> float:
    """How far below the rock's `surface` (its top, y in m) the deepest of the cracks `which`
    ((n,) bool) lies, m; nan without any."""
    return float(surface - np.min(np.asarray(crack_y)[which])) if np.any(which) else float("nan")


def startup_damage(crack_distance: np.ndarray, crack_y: np.ndarray, engage_distance: float,
                   surface: float) -> tuple[int, float]:
    """The cracks that formed before the cut engaged (the tool's advance, `crack_distance` m, short
    of `engage_distance` m) and the depth below the rock's `surface` (its top, y in m) of the
    deepest of them, m (nan without such cracks). The tool's first touch of intact rock loads one
    grain at its tip, and can break the block far from the cut (benchmarks/RESULTS.md, "The first
    touch cracks the block"): these are the numbers that show it."""
    before = np.asarray(crack_distance) < engage_distance
    return int(before.sum()), deepest_crack(crack_y, surface, before)


def cumulative_cracks(cracks: np.ndarray, times: np.ndarray) -> dict[str, np.ndarray]:
    """Cracks formed up to each of `times` (s), by mode: {"tensile", "shear", "total"} -> (n,) int."""
    t = np.sort(cracks["time"][cracks["mode"] == "tensile"])
    s = np.sort(cracks["time"][cracks["mode"] == "shear"])
    tensile = np.searchsorted(t, times, side="right")
    shear = np.searchsorted(s, times, side="right")
    return {"tensile": tensile, "shear": shear, "total": tensile + shear}


def tensile_shear_ratio(tensile: int, shear: int) -> float:
    """Tensile over shear crack count; nan without shear cracks."""
    return tensile / shear if shear else float("nan")


def fragment_labels(n: int, bond_pairs: np.ndarray, intact: np.ndarray) -> np.ndarray:
    """Fragment label of each of `n` particles: connected components of the intact bonds,
    numbered by each component's smallest particle index. (n,) int."""
    pairs = np.ascontiguousarray(bond_pairs, dtype=np.int64).reshape(-1, 2)
    return _core.components(int(n), pairs, np.ascontiguousarray(intact, dtype=bool))


def fixed_per_label(labels: np.ndarray, fixed: np.ndarray) -> np.ndarray:
    """How many fixed particles each fragment label holds, (max label + 1,): a label holding none is a chip."""
    return np.bincount(np.asarray(labels), weights=np.asarray(fixed, dtype=float))


def on_chips(labels: np.ndarray, fixed: np.ndarray) -> np.ndarray:
    """Per particle, whether its fragment is a chip (holds no fixed particle), (N,) bool: the main
    body may be several labels where cracks cut the fixed edges apart."""
    return fixed_per_label(labels, fixed)[np.asarray(labels)] == 0


#: A chip whose grains moved on average less than this fraction of the packing's mean grain radius
#: since the cut began is "in place": cracked free, and shifted in its socket, but not carried off.
#: The main body moves some 1e-3 radii or less (a review's dry and wet cuts), so every chip has
#: moved; there is no natural gap in how far (a wet cut had 13 of 31 chips between 0.25 and 1
#: radius), so the count depends on this choice, and fragments.csv gives each chip's displacement.
IN_PLACE_RADII = 0.5


def fragments(labels: np.ndarray, radii: np.ndarray, fixed: np.ndarray, positions: np.ndarray,
              start: np.ndarray | None = None) -> dict:
    """The chips of a fragment labelling: every component holding no fixed particle (`radii` m,
    `positions` (N, 2) m).

    Returns main_body_label (the component with the most fixed particles), main_body_area (m^2, the
    disks of every component holding a fixed particle), and per chip: label, particles, area (m^2,
    the sum of its disks' areas) and centroid (m, area-weighted), largest first. With `start`, the
    particles' positions when the cut began ((N, 2) m), also each chip's displacement (m, the
    area-weighted mean of its grains' distances from there) and in_place (it moved less than
    IN_PLACE_RADII of the mean grain radius: cracks cut it free where it lies, and it is still
    there). Removed area counts these chips as it counts the others.
    """
    labels = np.asarray(labels)
    area = np.pi * np.asarray(radii) ** 2
    count = np.bincount(labels)
    areas = np.bincount(labels, weights=area)
    held = fixed_per_label(labels, fixed)
    cx = np.bincount(labels, weights=area * positions[:, 0])
    cy = np.bincount(labels, weights=area * positions[:, 1])
    chip = np.flatnonzero((held == 0) & (count > 0))  # a label no particle has is no chip
    chip = chip[np.argsort(-areas[chip], kind="stable")]
    out = {
        "main_body_label": int(np.argmax(held)) if held.any() else -1,
        "main_body_area": float(areas[held > 0].sum()),
        "label": chip,
        "particles": count[chip],
        "area": areas[chip],
        "centroid": np.column_stack([cx[chip] / areas[chip], cy[chip] / areas[chip]]),
    }
    if start is not None:
        moved = np.hypot(*(np.asarray(positions) - np.asarray(start)).T)
        out["displacement"] = np.bincount(labels, weights=area * moved)[chip] / areas[chip]
        out["in_place"] = out["displacement"] < IN_PLACE_RADII * float(np.mean(radii))
    return out


def area_d50(areas: np.ndarray) -> float:
    """The area-weighted median chip size d50, m^2: half the removed area lies in chips no larger.
    Unlike the plain median, it is not swamped by the single loose grains a cut sheds; nan
    without chips."""
    a = np.sort(np.asarray(areas, dtype=float))
    if len(a) == 0:
        return float("nan")
    return float(a[np.searchsorted(np.cumsum(a), 0.5 * a.sum())])


def tool_work(fx: np.ndarray, distance: np.ndarray) -> float:
    """The work the tool did on the rock, J/m: each record's Fx (N/m, the mean over its interval)
    times the distance the tool advanced over that interval (m, `distance` being the advance at
    each record's end, from 0 at the start). At constant speed a record's time mean is its mean
    over distance, so this is the integral of Fx over the cut."""
    d = np.asarray(distance, dtype=float)
    return float(np.dot(np.asarray(fx, dtype=float), np.diff(d, prepend=0.0))) if len(d) else 0.0


def specific_energy(work: float, removed_area: float) -> float:
    """The paper's Eq. 14, SE = F_R L / V, J/m^3, where F_R L is the tool's `work` over the whole
    cut (J/m; F_R its mean force over the cut distance L) and V the `removed_area` per metre of
    thickness (m^2, the original area less the main body's); nan if V = 0. The chips V hold every
    piece the cut removed, those of its first touch included, so the work is the whole cut's too
    (docs/decisions.md)."""
    return work / removed_area if removed_area > 0 else float("nan")


#: Where the work done on the rock goes, as the energy ledger (Simulation.energy) books it: the
#: ledger's entries summed into each sink, the pore water's being the work the grains did
#: against its pressure (the negated fluid_work).
WORK_SINKS = {
    "damping": ("damping",),
    "friction": ("friction",),
    "bond_break": ("bond_break",),
    "pore_water": ("fluid_work",),
    "stored": ("kinetic", "strain_contact", "strain_bond"),
}


def work_shares(ledger: dict | None) -> dict | None:
    """Each WORK_SINKS sink's share of the work supplied to the rock (the ledger's boundary_work:
    in a cut, the tool's work), dimensionless, and ledger_balance, the ledger's balance over that
    work: the sinks sum to 1 + ledger_balance, the balance being the energy the packing stored
    before any work was done, plus the ledger's error. None without a ledger or work supplied."""
    supplied = (ledger or {}).get("boundary_work", 0.0)
    if not supplied > 0:
        return None
    sign = {"fluid_work": -1.0}  # fluid_work is the pressure's work on the grains: the water took its negative
    shares = {sink: sum(sign.get(k, 1.0) * ledger[k] for k in keys) / supplied for sink, keys in WORK_SINKS.items()}
    return {**shares, "ledger_balance": ledger["balance"] / supplied}
