"""Time of the pore-pressure solver (issue: pore pressure, performance), CPU path.

1. The fluid update alone per particle and step, at 24,300 particles (the paper's block, packed as
   in dem_block.py) and at 250,000 (a hexagonal lattice of the paper's mean radius), every particle
   fixed so that only the fluid stage runs, on 1 and 2 threads.
2. The coupled DEM + fluid step on the paper's block with the wedge (dem_block.py's case with
   SEAWATER at 20 MPa ambient) in particle-steps per second, on 1 and 2 threads.

    python benchmarks/fluid.py [--steps 300] [--out benchmarks/fluid.json]
"""

from __future__ import annotations

import argparse
import json
import time

import numpy as np

import smsdem as sd
from dem_block import R_MAX, R_MIN, build, paper_block

FLUID = sd.SEAWATER
AMBIENT = 20e6


def fluid_only(x, r, threads, steps, fluid=FLUID):
    """Seconds of the fluid stage per step with every particle fixed (the DEM stages do next to nothing)."""
    sim = sd.Simulation.from_particles(
        x, r, density=3050.0, contact=sd.LinearContact(modulus=3.5e9), fixed=np.ones(len(x), bool),
        fluid=fluid, ambient_pressure=AMBIENT, threads=threads,
    )
    sim.step(5)
    before = sim.stage_times["fluid"]
    sim.step(steps)
    per_step = (sim.stage_times["fluid"] - before) / steps
    return {"particles": len(x), "threads": threads, "steps": steps, "diffusion_substeps": sim.diffusion_substeps,
            "ms_per_step": per_step * 1e3,
            "ns_per_particle_step": per_step / len(x) * 1e9}


def coupled(x, r, threads, steps):
    sim = build(x, r, threads, fluid=FLUID, ambient_pressure=AMBIENT)
    sim.step(200)
    before = dict(sim.stage_times)
    t0 = time.perf_counter()
    sim.step(steps)
    wall = time.perf_counter() - t0
    return {"particles": len(sim), "threads": threads, "steps": steps, "ms_per_step": wall / steps * 1e3,
            "particle_steps_per_second": len(sim) * steps / wall,
            "ms_per_step_by_stage": {k: (v - before[k]) / steps * 1e3 for k, v in sim.stage_times.items()}}


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--steps", type=int, default=300)
    ap.add_argument("--out", default=None)
    args = ap.parse_args()
    block = paper_block()
    r_mean = 0.5 * (R_MIN + R_MAX)
    big = sd.hexagonal_lattice(500, 500, r_mean)
    cases = [block, (big, np.full(len(big), r_mean))]
    result = {
        "fluid_only": [fluid_only(x, r, t, args.steps if len(x) < 1e5 else max(20, args.steps // 10))
                       for x, r in cases for t in (1, 2)],
        "coupled": [coupled(*block, t, args.steps) for t in (1, 2)],
    }
    for f in result["fluid_only"]:
        print(f"fluid alone, {f['particles']} particles, {f['threads']} thread(s): {f['ms_per_step']:.2f} ms/step, "
              f"{f['ns_per_particle_step']:.0f} ns per particle-step")
    for c in result["coupled"]:
        stages = ", ".join(f"{k} {v:.2f}" for k, v in c["ms_per_step_by_stage"].items())
        print(f"coupled, {c['threads']} thread(s): {c['particle_steps_per_second'] / 1e6:.2f} M particle-steps/s, "
              f"{c['ms_per_step']:.2f} ms/step ({stages} ms)")
    if args.out:
        with open(args.out, "w") as f:
            json.dump(result, f, indent=2)


if __name__ == "__main__":
    main()
