"""What a rock that drains fast costs: the fluid update alone on the paper's block (24,300 fixed
particles, as in fluid.py) at permeabilities that take 1, 2, 4, 8 and 16 explicit diffusion steps
an update (Simulation.diffusion_substeps), on 1 and 2 threads.

    python benchmarks/substeps.py [--steps 200] [--out benchmarks/substeps.json]
"""

from __future__ import annotations

import argparse
import dataclasses
import json

from dem_block import paper_block
from fluid import FLUID, fluid_only

#: Permeabilities, m^2: the paper's, then 1.8, 3.7, 7.6 and 15.7 times the most one step takes
#: here (5.1e-13 m^2 at this block's dt of 1.79e-7 s).
PERMEABILITIES = (1e-15, 0.9e-12, 1.9e-12, 3.9e-12, 8e-12)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--steps", type=int, default=200)
    ap.add_argument("--out", default=None)
    args = ap.parse_args()
    x, r = paper_block()
    rows = [fluid_only(x, r, t, args.steps, dataclasses.replace(FLUID, permeability=k)) | {"permeability_m2": k}
            for t in (1, 2) for k in PERMEABILITIES]
    for t in (1, 2):
        mine = [row for row in rows if row["threads"] == t]
        one = mine[0]["ms_per_step"]
        for row in mine:
            n = row["diffusion_substeps"]
            extra = (row["ms_per_step"] - one) / (n - 1) if n > 1 else float("nan")
            row["ms_per_extra_substep"] = extra
            print(f"{t} thread(s), k = {row['permeability_m2']:.1e} m^2: {n:2d} steps an update, "
                  f"{row['ms_per_step']:.2f} ms per update, {extra:.2f} ms per step after the first")
    if args.out:
        with open(args.out, "w") as f:
            json.dump(rows, f, indent=2)


if __name__ == "__main__":
    main()
