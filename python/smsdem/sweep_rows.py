"""What a sweep's table (sweep.csv) holds for each case: its parameters, what the defaults stand
for, its summary's numbers, cutting theory for its tool and where its work went."""

from __future__ import annotations

from dataclasses import asdict

from .analysis import WORK_SINKS, work_shares
from .case import Case
from .cutting import CUTTING_DAMPING

#: A summary's values that are no column of their own: the shares have one column each (share_columns).
_NOT_COLUMNS = ("tool_work_shares",)


def row(name: str, case: Case, status: str, attempts: int, error, summary: dict | None) -> dict:
    """The table's row of case `name` (its folder), run `attempts` times to `status` ("done" or
    "failed", with its `error`), from its `summary` (None for a failed case)."""
    given = summary or {}
    summary = {k: v for k, v in given.items() if k not in _NOT_COLUMNS}
    # One cell: what the run warned of, sentence after sentence (the CSV has no lists).
    summary["warnings"] = " ".join(summary.get("warnings", []))
    # Where the fluid ran ("cpu", "gpu: ...", "none"), beside the case's backend, which it would replace.
    if "backend" in summary:
        summary["run_backend"] = summary.pop("backend")
    numbers = {k: v for k, v in summary.items() if isinstance(v, (int, float, str, bool)) or v is None}
    numbers.update(theory_columns(summary))  # None for a failed case
    numbers.update(share_columns(given))
    # What the case's defaults (None) stand for, and the rake angle the inclination and tip angle
    # give: what a study reads.
    width, height = case.block
    derived = {"width_m": width, "height_m": height, "permeability_m2": None if case.dry else case.fluid().permeability,
               "local_damping": CUTTING_DAMPING if case.damping is None else case.damping,
               "rake_angle_deg": case.cutter().rake_angle}
    return {"case": name, "status": status, "attempts": attempts, "error": error, **asdict(case), "rock": case.rock_name,
            **derived, **numbers}


def theory_columns(summary: dict) -> dict:
    """Cutting theory for a run's tool in the dry rock (its case's cutting_theory_n_per_m), a
    column each beside the forces: theory_nishimatsu_n_per_m, theory_evans_n_per_m (None without)."""
    theory = (summary.get("case") or {}).get("cutting_theory_n_per_m") or {}
    return {f"theory_{k}_n_per_m": theory.get(k) for k in ("nishimatsu", "evans")}


def share_columns(summary: dict) -> dict:
    """Where a run's work went, a column each: work_share_damping, ..., work_share_ledger_balance
    (None without). A summary saved before it gave tool_work_shares has them from its ledger."""
    shares = summary.get("tool_work_shares") or work_shares(summary.get("energy_j_per_m")) or {}
    return {f"work_share_{k}": shares.get(k) for k in (*WORK_SINKS, "ledger_balance")}
