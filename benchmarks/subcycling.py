"""Does sub-cycling the fluid (PoreFluid(interval=k): one fluid update every k DEM steps) leave a
cut unchanged? physics.md allows it only where a test shows so; this is that check for the cutting
case: black at 20 MPa, scale 0.2, 20 mm, seeds 1 and 2, k = 1, 2, 4, on the CPU path. The seed-to-
seed spread at k = 1 is the noise a change must stay within.

    python benchmarks/subcycling.py [--out benchmarks/subcycling.json]
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import time

import smsdem as sd
from smsdem.case import Case

KEYS = ("mean_force_n_per_m", "mean_peak_force_n_per_m", "cracks_tensile", "cracks_shear", "fragments",
        "specific_energy_j_per_m3")


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default=None)
    args = ap.parse_args()
    rows = []
    for seed in (1, 2):
        case = Case(rock="black", pressure=20e6, scale=0.2, distance=0.02, seed=seed)
        block = case.specimen()
        for k in (1, 2, 4):
            sim = sd.Simulation(block, case.cutter(), fluid=dataclasses.replace(sd.SEAWATER, interval=k),
                                ambient_pressure=case.pressure, backend="cpu")
            begun = time.perf_counter()
            s = sim.run(distance=case.distance).summary()
            rows.append({"seed": seed, "interval": k, "wall_s": time.perf_counter() - begun, **{key: s[key] for key in KEYS}})
            print(json.dumps(rows[-1]), flush=True)
    if args.out:
        with open(args.out, "w") as f:
            json.dump(rows, f, indent=2)


if __name__ == "__main__":
    main()
