"""A tool-design study from Python: which rake angle cuts the black SMS sample at 20 MPa for the least
force and energy? A sweep of the wedge's inclination (rake angle 90 - inclination - tip/2) over
packing seeds, each case in its own process and folder, with the trend figures against the rake
angle and cutting theory for each tool beside the forces.

    python examples/rake_angle.py                   # rake 5 to 25 deg, scale 0.2, seeds 1 and 2 (minutes)
    python examples/rake_angle.py --scale 0.1 --distance 0.01 --seeds 1   # a quicker look
    python examples/rake_angle.py --smoke           # two tools on a small block, for CI

Writes `out`/sweep.csv (one row per case: pandas.read_csv it), `out`/figures/*_vs_rake_angle.png
and each case's result folder; run it again and finished cases are skipped.
"""

from __future__ import annotations

import argparse
import math

import smsdem as sd


def study(inclinations, seeds, scale: float, distance, out: str, progress: bool = True) -> sd.sweeps.SweepResult:
    cases = [sd.Case(rock="black", pressure="20MPa", scale=scale, distance=distance, inclination=i, seed=seed)
             for i in inclinations for seed in seeds]
    return sd.sweep(cases, out, progress=progress)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default="runs/rake-angle", help="folder for the cases, sweep.csv and figures/")
    ap.add_argument("--scale", type=float, default=0.2, help="geometry scale, 1 = the paper's block and depth")
    ap.add_argument("--distance", default="20mm", help="cut distance, m or e.g. 20mm")
    ap.add_argument("--seeds", default="1,2", help="packing seeds, comma-separated")
    ap.add_argument("--smoke", action="store_true", help="two tools on a small block, for CI, asserting what must hold")
    args = ap.parse_args()
    if args.smoke:
        result = study((40.0, 50.0), (1,), scale=0.1, distance=0.006, out=args.out, progress=False)
    else:
        seeds = [int(s) for s in args.seeds.split(",")]
        result = study((35.0, 40.0, 45.0, 50.0, 55.0), seeds, scale=args.scale, distance=args.distance, out=args.out)
    print(f"{'rake deg':>8} {'seed':>4} {'mean peak kN/m':>15} {'Nishimatsu kN/m':>16} {'SE MJ/m^3':>10}")
    for row in result.rows:
        peak, se = (row.get(k) or math.nan for k in ("mean_peak_force_n_per_m", "specific_energy_j_per_m3"))
        print(f"{row['rake_angle_deg']:8.1f} {row['seed']:4d} {peak / 1e3:15.2f} {(row['theory_nishimatsu_n_per_m'] or math.nan) / 1e3:16.2f} "
              f"{se / 1e6:10.3f}")
    print(f"wrote {result.table} and {len(result.figures)} figures in {args.out}/figures")
    if args.smoke:
        assert not result.failed, result.failed
        assert [p.name for p in result.figures][1] == "force_vs_rake_angle.png"
        # Cutting theory for each tool: a blunter wedge (smaller rake angle) takes more force.
        theory = sorted((r["rake_angle_deg"], r["theory_nishimatsu_n_per_m"]) for r in result.rows)
        assert theory[0][1] > theory[-1][1] > 0, theory


if __name__ == "__main__":  # each worker process imports this script afresh: only the parent sweeps
    main()
