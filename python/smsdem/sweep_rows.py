"""What a sweep's table (sweep.csv) holds for each case: its parameters, what the defaults stand
for, its summary's numbers, cutting theory for its tool and where its work went; the table
written, and a sweep's folder read back (SweepResult.load)."""

from __future__ import annotations

import csv
from dataclasses import asdict, dataclass, field
from pathlib import Path

from .analysis import WORK_SINKS, work_shares
from .case import Case
from .case_folder import CASE_FILE, finished
from .cutting import CUTTING_DAMPING

TABLE = "sweep.csv"
#: The folder of a sweep's trend figures, beside its cases' folders.
FIGURES = "figures"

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


@dataclass
class SweepResult:
    """One row per case: its folder name, status ("done" or "failed"; read back by `load`, also
    "unfinished"), attempts (None for a case found finished that no earlier sweep.csv lists),
    error, the case's parameters and its summary numbers."""

    rows: list[dict]
    table: Path
    failed: list[str] = field(default_factory=list)
    #: The trend figures drawn (`trend_figures`): none unless the finished cases vary more than the seed.
    figures: list[Path] = field(default_factory=list)

    @classmethod
    def load(cls, out) -> "SweepResult":
        """The sweep run into the folder `out` (`smsdem sweep`'s or `sd.sweep`'s), from the cases
        its sweep.csv names: a case finished in its folder has its row from its case.json and
        summary, as the sweep gave it (numbers as numbers); any other its row as sweep.csv holds
        it (text), with the status "failed" (and its error) or "unfinished" (interrupted, not run
        yet, or its folder gone). Its figures are the trend figures in out/figures."""
        out = Path(out)
        try:
            with open(out / TABLE, newline="") as f:
                listed = list(csv.DictReader(f))
        except OSError:
            raise ValueError(f"{out}: no {TABLE} here; is it a sweep's folder?") from None
        rows = []
        for r in listed:
            name = r["case"]
            case = Case.from_folder(out / name) if (out / name / CASE_FILE).exists() else None
            # (done_in: a case being cut further has a finished summary of the shorter cut a while.)
            summary = finished(out / name) if case is not None and case.done_in(out / name) else None
            if summary is None:
                rows.append({**r, "status": "failed" if r.get("status") == "failed" else "unfinished"})
            else:
                rows.append(row(name, case, "done", _attempts(r), None, summary))
        return cls(rows=rows, table=out / TABLE, failed=[r["case"] for r in rows if r["status"] == "failed"],
                   figures=sorted((out / FIGURES).glob("*_vs_*.png")))

    def result(self, name: str):
        """The Result of case `name` (its folder, a row's "case"), read from its folder."""
        from .result import Result

        if name not in {r["case"] for r in self.rows}:
            raise ValueError(f"result: no case {name!r} in {self.table}")
        return Result.load(self.table.parent / name)

    def dataframe(self):
        """The rows as a pandas DataFrame (pandas must be installed)."""
        try:
            import pandas as pd
        except ImportError:
            raise ImportError("SweepResult.dataframe needs pandas: pip install pandas (or read sweep.csv)") from None
        return pd.DataFrame(self.rows)


def attempts_in(table: Path) -> dict[str, int]:
    """Each case's attempts as an earlier run of the sweep recorded them in `table` (none if absent)."""
    try:
        with open(table, newline="") as f:
            return {r["case"]: n for r in csv.DictReader(f) if (n := _attempts(r)) is not None}
    except OSError:
        return {}


def _attempts(r: dict) -> int | None:
    """A sweep.csv row's attempts, None where it records none."""
    return int(r["attempts"]) if (r.get("attempts") or "").isdigit() else None


def write_table(path: Path, rows: list[dict]) -> None:
    """`rows` as CSV (the union of their keys, in first-seen order), atomically. Text cells have
    their commas as semicolons and their line breaks as spaces: numpy.genfromtxt, which knows no
    quoting, reads the file as pandas does."""
    header = list(dict.fromkeys(k for r in rows for k in r))
    tmp = path.with_suffix(".csv.tmp")
    with open(tmp, "w", newline="") as f:
        w = csv.DictWriter(f, header)
        w.writeheader()
        w.writerows({k: _plain(v) for k, v in r.items()} for r in rows)
    tmp.replace(path)


def _plain(value):
    return " ".join(value.replace(",", ";").splitlines()) if isinstance(value, str) else value
