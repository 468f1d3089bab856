"""Particle order and speed: the paper's block as packed (random order in space) against the same
particles in spatial order (`smsdem.specimen.spatial_order`), dry and with SEAWATER at 20 MPa,
2 threads (issue 4).

    cd benchmarks && python3 order.py [--steps 600]
"""

from __future__ import annotations

import argparse
import time

import numpy as np

import smsdem as sd
from dem_block import HEIGHT, R_MAX, R_MIN, WIDTH, build


def rate(x, r, steps, **wet) -> float:
    sim = build(x, r, 2, **wet)
    sim.step(steps // 2)
    t0 = time.perf_counter()
    sim.step(steps)
    return len(x) * steps / (time.perf_counter() - t0)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--steps", type=int, default=600)
    args = ap.parse_args()
    x, r = sd.specimen.pack_rectangle(WIDTH, HEIGHT, R_MIN, R_MAX, seed=1)
    order = sd.specimen.spatial_order(x, 4.0 * R_MAX)
    for name, (xs, rs) in (("as packed", (x, r)), ("spatial order", (x[order], r[order]))):
        pairs = sd._core.pairs_within(xs, rs, 1e-4)
        spread = np.abs(pairs[:, 0] - pairs[:, 1]).mean()
        dry = rate(xs, rs, args.steps)
        wet = rate(xs, rs, args.steps, fluid=sd.SEAWATER, ambient_pressure=20e6)
        print(f"{name}: neighbours {spread:.0f} indices apart; dry {dry / 1e6:.2f}, coupled {wet / 1e6:.2f} M particle-steps/s")


if __name__ == "__main__":
    main()
