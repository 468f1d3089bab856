"""Is a rock's biaxial peak rate-sensitive, or is one specimen's change chaos? The biaxial test
(the paper's 25 x 50 mm specimen, confining 2, 5, 8 and 10 MPa) of several packings at the
default platen speed and at half of it. One specimen's peak can move by more than the 3 % the rate
test allows (WHITE's seed 0 moved 10.6 % at 8 MPa, benchmarks/rates-white.json); the mean change
over packings, beside its paired standard error, tells a rate effect (a mean change several
standard errors from zero) from chaos (changes of both signs that average out).

    python benchmarks/biaxial_rates.py [--rock white] [--seeds 0-5] [--out benchmarks/biaxial-rates-white.json]
"""

import argparse
import inspect
import json
import multiprocessing
from concurrent.futures import ProcessPoolExecutor

import numpy as np

from smsdem.lab import biaxial
from smsdem.materials import ROCKS

DEFAULT_SPEED = inspect.signature(biaxial).parameters["platen_speed"].default


def peaks(rock_name: str, seed: int, speed: float) -> list[float]:
    """The biaxial peaks (Pa) of packing `seed` at `speed` (m/s), one per confining stress."""
    return biaxial(ROCKS[rock_name], seed=seed, platen_speed=speed).peak_stress_pa


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--rock", default="white", choices=sorted(ROCKS))
    ap.add_argument("--seeds", default="0-5", help="packings, first-last")
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--out", default=None)
    args = ap.parse_args()
    first, last = (int(v) for v in args.seeds.split("-"))
    seeds = list(range(first, last + 1))
    jobs = [(args.rock, s, v) for s in seeds for v in (DEFAULT_SPEED, DEFAULT_SPEED / 2)]
    with ProcessPoolExecutor(args.workers, mp_context=multiprocessing.get_context("spawn")) as pool:
        got = dict(zip(jobs, pool.map(peaks, *zip(*jobs))))
    fast = np.array([got[(args.rock, s, DEFAULT_SPEED)] for s in seeds])
    slow = np.array([got[(args.rock, s, DEFAULT_SPEED / 2)] for s in seeds])
    change = slow / fast - 1.0  # (seed, confining)
    mean, se = change.mean(axis=0), change.std(axis=0, ddof=1) / np.sqrt(len(seeds))
    confining = inspect.signature(biaxial).parameters["confining"].default
    for k, s3 in enumerate(confining):
        each = ", ".join(f"{100 * c:+.1f}" for c in change[:, k])
        print(f"{s3 / 1e6:g} MPa: half the rate moves the peak by {each} % (seeds {args.seeds}); "
              f"mean {100 * mean[k]:+.2f} +- {100 * se[k]:.2f} % (standard error)")
    if args.out:
        with open(args.out, "w") as f:
            json.dump({"command": f"python benchmarks/biaxial_rates.py --rock {args.rock} --seeds {args.seeds}",
                       "rock": args.rock, "seeds": seeds, "confining_pa": list(confining),
                       "platen_speed_m_per_s": DEFAULT_SPEED, "peaks_at_default_pa": fast.tolist(),
                       "peaks_at_half_pa": slow.tolist(), "relative_change": change.tolist(),
                       "mean_change": mean.tolist(), "standard_error": se.tolist()}, f, indent=2)


if __name__ == "__main__":
    main()
