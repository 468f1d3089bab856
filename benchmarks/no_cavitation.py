"""The paper's block cut at 0 MPa with pore water that never cavitates (benchmarks/RESULTS.md,
"Between 0 and 10 MPa: where the cavitation floor lets go"): the suction of the dilating cut zone
is then bounded by nothing, as at high ambient pressure, where smsdem's water stops at its vapour
pressure (-0.099 MPa gauge, PoreFluid.cavitation). Everything else is `smsdem cut --scale 1
--distance 40mm --pressure 0 --damping 0.4` (seed 1), which a Case cannot run without the floor.

    python benchmarks/no_cavitation.py --out runs/no-cavitation [--seed 1] [--threads 1]
"""

from __future__ import annotations

import argparse
import dataclasses

import paper_block_variant
import smsdem as sd


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", required=True)
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--threads", type=int, default=None)
    parser.add_argument("--damping", type=float, default=0.4)
    args = parser.parse_args()
    case = sd.Case(scale=1.0, distance=0.04, pressure=0.0, damping=args.damping, seed=args.seed, threads=args.threads)
    paper_block_variant.cut(case, args.out, fluid=dataclasses.replace(case.fluid(), cavitation=False))


if __name__ == "__main__":
    main()
