"""Where the tool's work went in saved cuts (benchmarks/RESULTS.md, "Where the tool's work goes"):
each run's energy ledger (its summary's energy_j_per_m) as shares of the work done on the rock
(smsdem.analysis.work_shares), averaged over the runs of one rock and pressure, as a markdown table.
It reads summaries only, so it takes the runs recorded before the summaries gave the shares too.

    python benchmarks/work_shares.py benchmarks/paper-size-0.1m benchmarks/paper-size-*MPa-0.1m
    python benchmarks/work_shares.py benchmarks/paper-scale-0.2/*-seed*
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import numpy as np

from smsdem.analysis import WORK_SINKS, work_shares


def shares_by_case(folders) -> dict:
    """{(rock, pressure MPa): [shares of each run]} of the summaries in `folders`."""
    cases: dict = {}
    for folder in folders:
        summary = json.loads((Path(folder) / "summary.json").read_text())
        key = (summary["case"]["rock"], summary["case"]["ambient_pressure_pa"] / 1e6)
        cases.setdefault(key, []).append(work_shares(summary["energy_j_per_m"]))
    return cases


def table(cases: dict) -> str:
    """A markdown row per rock and pressure: the runs' mean share of each sink, %."""
    columns = [*WORK_SINKS, "ledger_balance"]
    lines = ["| rock | MPa | runs | " + " | ".join(columns) + " |", "|---" * (len(columns) + 3) + "|"]
    for (rock, pressure), runs in sorted(cases.items()):
        means = [100 * np.mean([r[k] for r in runs]) for k in columns]
        lines.append(f"| {rock} | {pressure:g} | {len(runs)} | " + " | ".join(f"{m:.1f}" for m in means) + " |")
    return "\n".join(lines)


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("folders", nargs="+", help="result folders, each with its summary.json")
    print(table(shares_by_case(parser.parse_args().folders)))
