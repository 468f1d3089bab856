"""The fluid pass on the CPU path and on the GPU path (issue: the GPU path, performance).

At 24,300 particles (the paper's block, packed as in dem_block.py), 250,000 and 1,000,000 (hexagonal
lattices of the paper's mean radius), every particle fixed and squeezed slowly (1/s each way) so
that only the fluid stage runs and the pressures move: milliseconds per fluid update on the CPU
(the given thread counts) and on the GPU, the GPU's time split into upload, the stages and
download, and the largest GPU-CPU differences after the run (pressure relative to the ambient,
force relative to the largest force).

Then the coupled cut on the paper's block with the fluid on either path (issue 6's speed target).

    python benchmarks/gpu.py [--threads 2] [--sizes 24300 250000 1000000] [--coupled-steps 300] [--out FILE]
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import sys
import time

import numpy as np

import smsdem as sd

sys.path.insert(0, os.path.dirname(__file__))
from dem_block import R_MAX, R_MIN, build, paper_block  # noqa: E402

AMBIENT = 20e6
RATE = 1.0  # 1/s squeeze each way


def particles(size: int):
    if size == 24_300:
        return paper_block()
    side = int(round(np.sqrt(size)))
    r = 0.5 * (R_MIN + R_MAX)
    x = sd.hexagonal_lattice(side, side, r)
    return x, np.full(len(x), r)


def squeezed(x, r, backend, threads):
    c = 0.5 * (x.min(axis=0) + x.max(axis=0))
    return sd.Simulation.from_particles(
        x, r, density=3050.0, contact=sd.LinearContact(modulus=3.5e9), fixed=np.ones(len(x), bool),
        velocities=-RATE * (x - c), fluid=sd.SEAWATER, ambient_pressure=AMBIENT, threads=threads, backend=backend,
    )


def timed(sim, steps):
    # Each GPU phase waited for, so that upload, stages and download are timed apart.
    sim._engine._gpu_profile(True)
    sim.step(2)  # the first update allocates and uploads everything
    before = dict(sim.stage_times)
    t0 = time.perf_counter()
    sim.step(steps)
    wall = time.perf_counter() - t0
    after = sim.stage_times
    per = {k: (after[k] - before[k]) / steps * 1e3 for k in after if k.startswith("fluid")}
    return {"backend": sim.backend, "ms_per_update": per.pop("fluid"), "ms_per_step_wall": wall / steps * 1e3,
            "ms_by_phase": per}


def compare(size, threads, steps):
    x, r = particles(size)
    row = {"particles": len(x), "steps": steps, "cpu": []}
    sims = {}
    for t in threads:
        sims["cpu"] = squeezed(x, r, "cpu", t)
        row["cpu"].append({"threads": t, **timed(sims["cpu"], steps)})
    sims["gpu"] = squeezed(x, r, "gpu", threads[-1])
    row["gpu"] = timed(sims["gpu"], steps)
    a, b = sims["cpu"], sims["gpu"]
    row["max_pressure_difference_of_ambient"] = float(np.abs(a.pore_pressure - b.pore_pressure).max() / AMBIENT)
    row["max_force_difference_of_largest"] = float(np.abs(a.fluid_force - b.fluid_force).max() / np.abs(a.fluid_force).max())
    row["boundary_flags_differing"] = int((a.boundary != b.boundary).sum())
    fastest = min(c["ms_per_update"] for c in row["cpu"])
    row["speedup_over_fastest_cpu"] = fastest / row["gpu"]["ms_per_update"]
    phases = row["gpu"]["ms_by_phase"]
    row["transfer_over_compute"] = (phases["fluid_upload"] + phases["fluid_download"]) / phases["fluid_compute"]
    return row


def coupled(threads, steps):
    """The paper-size cutting block (dem_block.py's, wet at 20 MPa) stepped with the fluid on the
    CPU and on the GPU (overlapping the DEM, as runs do): ms per coupled step and particle-steps per
    second, the number issue 6's speed target (about 11 M) is stated in."""
    x, r = paper_block()
    rows = []
    for backend in ("cpu", "gpu"):
        sim = build(x, r, threads, fluid=sd.SEAWATER, ambient_pressure=AMBIENT, backend=backend)
        sim.step(200)
        before, lists = dict(sim.stage_times), sim._engine.fluid()
        t0 = time.perf_counter()
        sim.step(steps)
        wall = time.perf_counter() - t0
        after = sim._engine.fluid()
        # The kernel lists both paths use are built on the CPU (and uploaded when rebuilt, on the
        # GPU path): their cost per step, against the fluid stage's.
        builds = after["kernel_list_builds"] - lists["kernel_list_builds"]
        build_s = after["kernel_list_build_s"] - lists["kernel_list_build_s"]
        rows.append({"backend": sim.backend, "threads": threads, "steps": steps, "ms_per_step": wall / steps * 1e3,
                     "kernel_list_builds": builds, "kernel_list_ms_per_step": build_s / steps * 1e3,
                     "particle_steps_per_second": len(sim) * steps / wall,
                     "ms_per_step_by_stage": {k: (v - before.get(k, 0.0)) / steps * 1e3 for k, v in sim.stage_times.items()}})
        print(f"coupled cut, {len(sim)} particles, {threads} threads, fluid on {sim.backend}: "
              f"{rows[-1]['ms_per_step']:.2f} ms/step, {rows[-1]['particle_steps_per_second'] / 1e6:.2f} M particle-steps/s; "
              f"{builds} kernel-list builds, {rows[-1]['kernel_list_ms_per_step']:.3f} ms/step", flush=True)
    return rows


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--threads", type=int, nargs="+", default=[2])
    ap.add_argument("--sizes", type=int, nargs="+", default=[24_300, 250_000, 1_000_000])
    ap.add_argument("--steps", type=int, default=None, help="fluid updates timed (default 2e6 / particles, at least 5)")
    ap.add_argument("--coupled-steps", type=int, default=300, help="steps of the coupled cut timed (0: none)")
    ap.add_argument("--out", default=None)
    args = ap.parse_args()
    adapter, software = sd.backend.adapter()
    result = {"adapter": adapter, "software_adapter": software, "machine": platform.platform(),
              "cpu_count": os.cpu_count(), "command": " ".join(sys.argv), "sizes": []}
    for size in args.sizes:
        steps = args.steps or max(5, int(2e6 / size))
        row = compare(size, args.threads, steps)
        result["sizes"].append(row)
        cpu = ", ".join(f"{c['threads']} threads {c['ms_per_update']:.2f}" for c in row["cpu"])
        g = row["gpu"]
        phases = ", ".join(f"{k[6:]} {v:.2f}" for k, v in g["ms_by_phase"].items())
        print(f"{row['particles']:>9} particles: CPU {cpu} ms; GPU {g['ms_per_update']:.2f} ms ({phases}); "
              f"speed-up {row['speedup_over_fastest_cpu']:.2f}x, transfers/compute {row['transfer_over_compute']:.2f}; "
              f"differences p {row['max_pressure_difference_of_ambient']:.1e}, F {row['max_force_difference_of_largest']:.1e}, "
              f"flags {row['boundary_flags_differing']}", flush=True)
    if args.coupled_steps:
        result["coupled"] = [row for t in args.threads for row in coupled(t, args.coupled_steps)]
    if args.out:
        with open(args.out, "w") as f:
            json.dump(result, f, indent=2)


if __name__ == "__main__":
    main()
