"""The paper's block cut with its cracks open to the sea (benchmarks/RESULTS.md, "Cracks open to
the sea"): every grain that has lost a bond is held at the ambient pressure, as the free surface
is, as if each crack filled with seawater the moment it opened. smsdem's solver flags a grain as
free surface by its neighbourhood alone (the position divergence), so a crack a few microns wide
inside the block leaves its faces undrained, and only the rock's permeability (1e-15 m^2) lets
water in. This bounds from above what drainage through the cracks can do to the pressure effect.

The cut is `smsdem cut --scale 1 --distance 40mm --pressure P --damping 0.4` (seed 1) with the
cracked grains' pressure set to the ambient every `--every` steps (10: 1.8 us), outside the core
(a Case has no such option); each reset is one more fluid pass (set_pore_pressure), some 10 % of
the run's time.

    python benchmarks/crack_drainage.py --pressure 10e6 --out runs/crack-drainage [--every 10] [--threads 1]
"""

from __future__ import annotations

import argparse

import numpy as np

import paper_block_variant
import smsdem as sd


def drain_cracks(sim, every: int, ambient: float) -> None:
    """Make `sim.step` hold the grains of every broken bond at the `ambient` pressure (Pa), every
    `every` steps."""
    cracked = np.zeros(len(sim), bool)
    step = sim.step
    seen = 0

    def drained(n: int = 1) -> None:
        nonlocal seen
        done = 0
        while done < n:
            k = min(every, n - done)
            step(k)
            done += k
            count = sim._engine.crack_count
            if count > seen:
                c = sim.cracks
                cracked[c["i"]] = cracked[c["j"]] = True
                seen = count
            if cracked.any():
                p = np.array(sim.pore_pressure)
                p[cracked] = ambient
                sim.set_pore_pressure(p)

    sim.step = drained


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", required=True)
    parser.add_argument("--pressure", type=float, default=10e6, help="ambient water pressure, Pa")
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--every", type=int, default=10, help="steps between the cracked grains' resets")
    parser.add_argument("--threads", type=int, default=None)
    parser.add_argument("--distance", type=float, default=0.04, help="cut, m")
    parser.add_argument("--scale", type=float, default=1.0)
    args = parser.parse_args()
    case = sd.Case(scale=args.scale, distance=args.distance, pressure=args.pressure, damping=0.4, seed=args.seed,
                   threads=args.threads)
    paper_block_variant.cut(case, args.out, prepare=lambda sim: drain_cracks(sim, args.every, case.pressure))


if __name__ == "__main__":
    main()
