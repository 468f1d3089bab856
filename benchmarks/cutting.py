"""Wall time of the paper-size cutting case (issue: cutting, benchmark): the black sample's
300 x 120 mm block (about 24,300 disks), saturated, cut by the 15 mm deep wedge at 1 m/s on the
machine's cores, with the time of each stage of the step. The run's result folder is kept: its
0 MPa mean peak force is the full-geometry number the paper report sets beside cutting theory.

A 0.1 m cut is about a million steps; `--distance` shorter than that is extrapolated to 0.1 m by
the time per step, which barely changes along the cut (the same particles, contacts and bonds).

    python benchmarks/cutting.py [--distance 0.04] [--pressure 0] [--out runs/paper-size-0MPa]
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import time
from pathlib import Path

import smsdem as sd
from smsdem.case import Case

FULL_CUT = 0.1  # m, the paper-size run


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--distance", type=float, default=0.04, help="cut distance, m")
    ap.add_argument("--pressure", type=float, default=0.0, help="ambient pressure, Pa")
    ap.add_argument("--threads", type=int, default=None)
    ap.add_argument("--out", default="runs/paper-size-0MPa", help="the run's result folder")
    ap.add_argument("--record", default="benchmarks/cutting.json", help="where the timing goes")
    ap.add_argument("--overwrite", action="store_true", help="replace an earlier run in --out")
    args = ap.parse_args()
    case = Case(rock="black", pressure=args.pressure, scale=1.0, distance=args.distance, threads=args.threads)
    t0 = time.perf_counter()
    result = case.run(args.out, overwrite=args.overwrite)
    total = time.perf_counter() - t0
    s = json.loads((Path(args.out) / "summary.json").read_text())
    per_step = s["wall_time_s"] / s["steps"]
    record = {
        "machine": f"{platform.node()}, {os.cpu_count()} cores, {platform.processor() or platform.machine()}",
        "command": f"python benchmarks/cutting.py --distance {args.distance} --pressure {args.pressure:g}"
                   + (f" --threads {args.threads}" if args.threads else ""),
        "smsdem": sd.__version__, "particles": s["particles"], "bonds": int(len(result.bond_pairs)), "dt_s": s["dt_s"],
        "cut_m": s["cut_distance_m"], "steps": s["steps"], "run_wall_s": s["wall_time_s"],
        "packing_and_files_s": total - s["wall_time_s"], "ms_per_step": per_step * 1e3,
        "particle_steps_per_second": s["particles"] / per_step,
        "ms_per_step_by_stage": {k: v / s["steps"] * 1e3 for k, v in s["stage_times_s"].items()},
        "extrapolated_wall_h_for_0.1_m": FULL_CUT / (case.speed * s["dt_s"]) * per_step / 3600,
        "mean_force_n_per_m": s["mean_force_n_per_m"], "mean_peak_force_n_per_m": s["mean_peak_force_n_per_m"],
    }
    Path(args.record).write_text(json.dumps(record, indent=2) + "\n")
    print(json.dumps(record, indent=2))


if __name__ == "__main__":
    main()
