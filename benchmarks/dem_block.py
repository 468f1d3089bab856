"""Throughput of the DEM core on the paper's block (issue: DEM core, performance).

A bonded block of 300 x 120 mm with radii uniform in [0.5, 0.75] mm (about 24,300 particles and
52,000 bonds, Dai, Li & Li 2022 section 4.2), right and bottom edges fixed, the paper's black-sample
micro parameters with 40 % soft particles, and the 60-degree wedge moving into it at 1 m/s.
Reports particle-steps per second on 1 and 2 threads, the time per stage and the peak memory;
with --yade, the same block in Yade (benchmarks/yade_block.py, Debian's `yade` package) on 1 and 2
threads for comparison.

    python benchmarks/dem_block.py [--steps 2000] [--yade] [--out benchmarks/dem_block.json]
"""

from __future__ import annotations

import argparse
import json
import platform
import resource
import shutil
import subprocess
import tempfile
import time
from pathlib import Path

import numpy as np

import smsdem as sd

WIDTH, HEIGHT, R_MIN, R_MAX = 0.30, 0.12, 0.5e-3, 0.75e-3
BOND_GAP = 2.5e-5  # m: gives about 52,000 bonds on this packing, as in the paper


def paper_block() -> tuple[np.ndarray, np.ndarray]:
    """The paper's 300 x 120 mm block packed with seed 1, its particles in spatial order as a
    Specimen lists them (positions m, radii m)."""
    x, r = sd.specimen.pack_rectangle(WIDTH, HEIGHT, R_MIN, R_MAX, seed=1)
    order = sd.specimen.spatial_order(x, 4.0 * R_MAX)
    return x[order], r[order]


def build(x, r, threads, **wet):
    """The cutting block; `wet` passes fluid= and ambient_pressure= on to from_particles."""
    soft = np.random.default_rng(1).random(len(x)) < 0.4
    fixed = (x[:, 0] > WIDTH - 2 * R_MAX) | (x[:, 1] < 2 * R_MAX)
    sim = sd.Simulation.from_particles(
        x, r, density=3050.0,
        contact=sd.LinearContact(modulus=3.5e9, stiffness_ratio=1.0, friction=0.5),
        bond=sd.ParallelBond(modulus=34e9, tensile_strength=13.4e6, cohesion=9.8e6, stiffness_ratio=1.0),
        bond_gap=BOND_GAP, soft=soft, fixed=fixed, damping=0.1, threads=threads, **wet,
    )
    top = x[:, 1].max() + R_MAX
    sim.add_wall(sd.tools.wedge_polygon([0.0, top - 0.015], length=0.04), velocity=(1.0, 0.0), friction=0.5)
    return sim


def measure(x, r, threads, steps, repeats=3):
    """Times `steps` steps `repeats` times after a warm-up; reports the median repeat."""
    sim = build(x, r, threads)
    sim.step(2000)  # warm-up: the stress locked in by the packing settles, caches fill
    samples = []
    for _ in range(repeats):
        before, rebuilds = dict(sim.stage_times), sim.neighbour_rebuilds
        t0 = time.perf_counter()
        sim.step(steps)
        wall = time.perf_counter() - t0
        stages = {k: (v - before[k]) / steps * 1e3 for k, v in sim.stage_times.items()}
        samples.append((wall, stages, sim.neighbour_rebuilds - rebuilds))
    wall, stages, rebuilds = sorted(samples, key=lambda s: s[0])[len(samples) // 2]
    return {
        "threads": threads,
        "steps": steps,
        "repeats": repeats,
        "seconds_median": wall,
        "seconds_all": [s[0] for s in samples],
        "particle_steps_per_second": len(sim) * steps / wall,
        "ms_per_step": wall / steps * 1e3,
        "ms_per_step_by_stage": stages,
        "neighbour_rebuilds": rebuilds,
        "cracks": len(sim.cracks),
    }


def measure_yade(x, r, dt, steps):
    """Runs yade_block.py on the same packing with 1 and 2 threads; [] when yade is not installed."""
    if shutil.which("yade") is None:
        return []
    runs = []
    with tempfile.TemporaryDirectory() as tmp:
        block = Path(tmp) / "block.npz"
        fixed = (x[:, 0] > WIDTH - 2 * R_MAX) | (x[:, 1] < 2 * R_MAX)
        np.savez(block, x=x, r=r, fixed=fixed, bond_gap=BOND_GAP, dt=dt)
        script = Path(__file__).with_name("yade_block.py")
        for threads in (1, 2):
            out = Path(tmp) / f"yade{threads}.json"
            subprocess.run(["yade", f"-j{threads}", "-n", "-x", str(script), str(block), str(steps), str(out)],
                           check=True, capture_output=True)
            runs.append(json.loads(out.read_text()))
    return runs


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--steps", type=int, default=2000)
    ap.add_argument("--yade", action="store_true", help="also time the same block in Yade, if installed")
    ap.add_argument("--out", default=None, help="write the results as JSON here")
    args = ap.parse_args()
    t0 = time.perf_counter()
    x, r = paper_block()
    packing_s = time.perf_counter() - t0
    probe = build(x, r, None)
    result = {
        "machine": f"{platform.node()} {platform.processor() or platform.machine()}",
        "particles": len(probe),
        "bonds": len(probe.bonds),
        "dt_s": probe.dt,
        "packing_seconds": packing_s,
        "runs": [measure(x, r, t, args.steps) for t in (1, 2)],
        "peak_rss_mib": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024,
        "yade": measure_yade(x, r, probe.dt, min(args.steps, 500)) if args.yade else [],
    }
    for run in result["runs"]:
        stages = ", ".join(f"{k} {v:.3f}" for k, v in run["ms_per_step_by_stage"].items())
        print(f"{run['threads']} thread(s): {run['particle_steps_per_second'] / 1e6:.2f} M particle-steps/s, "
              f"{run['ms_per_step']:.3f} ms/step ({stages} ms), {run['neighbour_rebuilds']} rebuilds")
    print(f"{result['particles']} particles, {result['bonds']} bonds, dt {result['dt_s']:.3e} s, "
          f"packing {packing_s:.1f} s, peak RSS {result['peak_rss_mib']:.0f} MiB")
    for run in result["yade"]:
        print(f"yade, {run['threads']} thread(s): {run['particle_steps_per_second'] / 1e6:.2f} M particle-steps/s "
              f"({run['bonds']} cohesive links)")
    if args.out:
        with open(args.out, "w") as f:
            json.dump(result, f, indent=2)


if __name__ == "__main__":
    main()
