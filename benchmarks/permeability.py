"""How much the water pressure raises the cutting force depends on how fast the pore pressure
drains: the black sample cut at scale 0.2 (3 mm deep, 1 m/s) at 30 MPa for several rock
permeabilities, and at 0 MPa, over three packings. Reads a sweep folder, writes the table (the
means and sample standard deviations over the seeds) and one figure.

    smsdem sweep runs/perm.toml --workers 2       # the cases: see the RESULTS.md section
    python benchmarks/permeability.py runs/permeability --out benchmarks/permeability

Several sweep folders (or their sweep.csv tables) may be given; their rows are read together.
"""

import argparse
import csv
from pathlib import Path

import numpy as np
from matplotlib.figure import Figure

from smsdem import SEAWATER
from smsdem.paper import PAPER_BLACK_MEAN_RISE, PAPER_BLACK_PEAKS_KN

#: What the table reports of each group of runs: (column, sweep.csv key, factor to the unit).
COLUMNS = (("mean force kN/m", "mean_force_n_per_m", 1e-3), ("mean peak force kN/m", "mean_peak_force_n_per_m", 1e-3),
           ("SE MJ/m^3", "specific_energy_j_per_m3", 1e-6))


def groups(rows):
    """The runs by (pressure Pa, permeability m^2), each a list of sweep.csv rows."""
    out = {}
    for row in rows:
        if row["status"] == "done":
            out.setdefault((float(row["pressure"]), float(row["permeability"])), []).append(row)
    return dict(sorted(out.items()))


def stats(rows, key, factor):
    v = np.array([float(r[key]) * factor for r in rows])
    return v.mean(), (v.std(ddof=1) if len(v) > 1 else 0.0)


def table(by) -> str:
    head = "| pressure MPa | permeability m^2 | D = M k / mu m^2/s | runs | " + " | ".join(c for c, _, _ in COLUMNS) + " |"
    lines = [head, "|" + "---|" * (4 + len(COLUMNS))]
    for (p, k), rows in by.items():
        cells = [f"{m:.2f} +- {s:.2f}" for m, s in (stats(rows, key, f) for _, key, f in COLUMNS)]
        d = SEAWATER.biot_modulus * k / SEAWATER.viscosity
        lines.append(f"| {p / 1e6:g} | {k:g} | {d:g} | {len(rows)} | " + " | ".join(cells) + " |")
    return "\n".join(lines) + "\n"


def figure(by) -> Figure:
    """The mean force and the mean peak force against k at 30 and 0 MPa, each beside the paper's
    rise from 0 to 30 MPa applied to this model's 0 MPa value."""
    fig = Figure(figsize=(10, 4.2))
    panels = (("mean_force_n_per_m", "mean cutting force", 1.0 + PAPER_BLACK_MEAN_RISE[-1]),
              ("mean_peak_force_n_per_m", "mean peak cutting force", PAPER_BLACK_PEAKS_KN[-1] / PAPER_BLACK_PEAKS_KN[0]))
    for ax, (key, name, rise) in zip(fig.subplots(1, 2), panels):
        for pressure, style in ((30e6, "o-"), (0.0, "s--")):
            points = [(k, *stats(rows, key, 1e-3)) for (p, k), rows in by.items() if p == pressure]
            if points:
                k, mean, sd = map(np.array, zip(*points))
                ax.errorbar(k, mean, yerr=sd, fmt=style, capsize=3, label=f"{pressure / 1e6:g} MPa")
        zero = [stats(rows, key, 1e-3)[0] for (p, _), rows in by.items() if p == 0.0]
        if zero:
            ax.axhline(rise * np.mean(zero), ls=":", color="grey", label=f"0 MPa x {rise:.2f}: the paper's rise to 30 MPa")
        ax.set_xscale("log")
        ax.set_xlabel("rock permeability k, m$^2$ (the paper: 1e-15)")
        ax.set_ylabel(f"{name}, kN/m")
        ax.legend(fontsize=8)
        ax.grid(alpha=0.3)
    fig.suptitle("Black sample, 3 mm deep at 1 m/s, means +- SD over three packings: the pressure effect drains away",
                 fontsize=10)
    fig.tight_layout()
    return fig


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("sweep", nargs="+", help="sweep folders (their sweep.csv) or sweep.csv files")
    ap.add_argument("--out", default="benchmarks/permeability")
    args = ap.parse_args()
    rows = []
    for sweep in map(Path, args.sweep):
        with open(sweep if sweep.is_file() else sweep / "sweep.csv") as f:
            rows += list(csv.DictReader(f))
    by = groups(rows)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    (out / "table.md").write_text(table(by))
    figure(by).savefig(out / "force_vs_permeability.png", dpi=120)
    print(table(by))


if __name__ == "__main__":
    main()
