"""Where a small simulation's time goes between threads (the issue standards: speed measured, not
asserted): the step of the cutting case at a few sizes, wet (SEAWATER at 20 MPa) and dry, on
rayon's global pool (threads=None, the default), on a pool of 1 and of 2 threads; the coupled step
of the paper's block (fluid.py's `coupled`) on the global pool and on 2 threads; and a UCS test of
the paper's 25 x 50 mm specimen on the global pool. Each is run twice, one after the other, to show
the scatter.

    python benchmarks/threads.py [--out benchmarks/threads.json]

RAYON_NUM_THREADS sets the global pool's size (all cores by default).
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import time
import warnings

import smsdem as sd
from dem_block import paper_block
from fluid import coupled
from smsdem import lab
from smsdem.case import Case

#: Case scales and the block they give (black, Case's default seed 1): 973, 1,286, 1,644 and
#: 6,079 particles.
SCALES = (0.2, 0.23, 0.26, 0.5)


def step_time(spec, case, threads, wet: bool) -> float:
    """Microseconds a step of the cut, after 1,000 steps of settling in, over ~3 million
    particle-steps."""
    sim = sd.Simulation(spec, case.cutter(), fluid=case.fluid() if wet else None,
                        ambient_pressure=case.pressure if wet else 0.0, threads=threads)
    sim.step(1000)
    n = max(500, int(3e6 / len(sim)))
    t0 = time.perf_counter()
    sim.step(n)
    return (time.perf_counter() - t0) / n * 1e6


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default=None)
    args = ap.parse_args()
    warnings.simplefilter("ignore")  # the software GPU adapter's notice, once per process
    rows = []
    for scale in SCALES:
        case = Case(rock="black", pressure=20e6, scale=scale)
        spec = case.specimen()
        for wet in (True, False):
            for threads in (None, 1, 2):
                us = [step_time(spec, case, threads, wet) for _ in range(2)]
                rows.append({"particles": len(spec.positions), "wet": wet, "threads": threads, "us_per_step": us})
                print(f"{len(spec.positions):6d} particles, {'wet' if wet else 'dry'}, threads={threads}: "
                      f"{us[0]:.0f}, {us[1]:.0f} us/step", flush=True)
    block, paper = paper_block(), []
    for threads in (None, 2):
        ms = [coupled(*block, threads, 300)["ms_per_step"] for _ in range(2)]
        paper.append({"particles": len(block[0]), "threads": threads, "ms_per_step": ms})
        print(f"the paper's block, {len(block[0])} particles, threads={threads}: {ms[0]:.2f}, {ms[1]:.2f} ms/step", flush=True)
    t0 = time.perf_counter()
    spec = sd.Specimen.rectangle(0.025, 0.05, sd.BLACK, seed=0)
    t1 = time.perf_counter()
    ucs = lab.uniaxial_compression(sd.BLACK, specimen=spec)
    t2 = time.perf_counter()
    pool = os.environ.get("RAYON_NUM_THREADS", f"{os.cpu_count()} (all cores)")
    print(f"UCS, {len(spec.positions)} particles, global pool of {pool}: packing {t1 - t0:.2f} s, "
          f"test {t2 - t1:.2f} s (UCS {ucs.ucs_pa / 1e6:.2f} MPa)")
    record = {"machine": f"{platform.node()}, {os.cpu_count()} cores", "smsdem": sd.__version__,
              "command": "python benchmarks/threads.py", "rayon_num_threads": pool, "steps": rows, "paper_block": paper,
              "ucs": {"particles": len(spec.positions), "packing_s": t1 - t0, "test_s": t2 - t1, "ucs_pa": ucs.ucs_pa}}
    if args.out:
        with open(args.out, "w") as f:
            json.dump(record, f, indent=2)


if __name__ == "__main__":
    main()
