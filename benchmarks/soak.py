"""Soak: a million steps of a small wet cut with the resident memory sampled (issue: reliability).
The memory must stay flat: only the records grow (one wall-force record per 1e-5 m of cut, one
crack per broken bond), which the run reports beside the samples.

    python benchmarks/soak.py [--steps 1000000] [--out benchmarks/soak.json]
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import resource
import time

import smsdem as sd

PAGE = os.sysconf("SC_PAGE_SIZE")


def rss_mib() -> float:
    with open("/proc/self/statm") as f:
        return int(f.read().split()[1]) * PAGE / 2**20


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--steps", type=int, default=1_000_000)
    ap.add_argument("--samples", type=int, default=20)
    ap.add_argument("--out", default="benchmarks/soak.json")
    args = ap.parse_args()
    block = sd.Specimen.rectangle(0.03, 0.012, sd.BLACK, seed=1)
    # Slow enough that a million steps stay inside the block: about 0.9 mm of cut.
    sim = sd.Simulation(block, sd.Cutter.wedge(depth=0.0015, speed=0.01), fluid=sd.SEAWATER, ambient_pressure=20e6)
    sim.run(distance=1e-5)  # settle and start the cutter
    samples, t0 = [], time.perf_counter()
    per = args.steps // args.samples
    for k in range(args.samples):
        sim.step(per)
        samples.append({"steps": (k + 1) * per, "rss_mib": round(rss_mib(), 2), "cracks": len(sim.cracks),
                        "records": len(sim.cutter.history)})
    wall = time.perf_counter() - t0
    record = {
        "machine": f"{platform.node()}, {os.cpu_count()} cores", "command": f"python benchmarks/soak.py --steps {args.steps}",
        "smsdem": sd.__version__, "particles": len(sim), "steps": args.steps, "wall_s": wall,
        "peak_rss_mib": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024, "samples": samples,
        "rss_growth_first_to_last_mib": samples[-1]["rss_mib"] - samples[0]["rss_mib"],
    }
    with open(args.out, "w") as f:
        json.dump(record, f, indent=2)
    print(json.dumps({k: v for k, v in record.items() if k != "samples"}, indent=2))
    for s in samples:
        print(s)


if __name__ == "__main__":
    main()
