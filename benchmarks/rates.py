"""Are the virtual lab tests slow enough? Each test of a rock at its default platen speed and at
half of it (issue 3: halving the rate must change the strength by less than 3 %). Paper-size
specimens, seed 0; biaxial at the paper's 2, 5, 8, 10 MPa; the Brazilian test's tensile strength
the mean over the twelve disks a preset carries (seeds 0 to 11), since one disk's split is chaotic
(benchmarks/RESULTS.md, "How many disks measure a tensile strength"), with each disk's beside it.

    python benchmarks/rates.py [--rock black] [--out benchmarks/rates.json]
"""

import argparse
import inspect
import json
import time

import numpy as np

from smsdem.calibrate import DISKS_PER_SPECIMEN
from smsdem.materials import ROCKS
from smsdem.lab import biaxial, brazilian, uniaxial_compression


def _compression(rock, speed):
    r = uniaxial_compression(rock, seed=0, platen_speed=speed)
    return {"ucs_pa": r.ucs_pa, "young_modulus_pa": r.young_modulus_pa}


def _splitting(rock, speed):
    each = [brazilian(rock, seed=k, platen_speed=speed).tensile_strength_pa for k in range(3 * DISKS_PER_SPECIMEN)]
    return {"tensile_strength_pa": float(np.mean(each)), "by_disk": each}


def _peaks(rock, speed):
    r = biaxial(rock, seed=0, platen_speed=speed)
    return {"peak_stress_pa": r.peak_stress_pa, "friction_angle_deg": r.fit.friction_angle_deg}


#: Each test: the lab function (for its default platen speed) and what is measured with it.
TESTS = {
    "uniaxial compression": (uniaxial_compression, _compression),
    "brazilian": (brazilian, _splitting),
    "biaxial": (biaxial, _peaks),
}
#: Values reported but not judged: an angle, and the single disks the mean is over.
UNJUDGED = ("friction_angle_deg", "by_disk")


def _change(slow, fast):
    if isinstance(slow, list):
        return max(abs(s / f - 1.0) for s, f in zip(slow, fast))
    return abs(slow / fast - 1.0)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--rock", default="black", choices=sorted(ROCKS))
    ap.add_argument("--out", default="benchmarks/rates.json")
    args = ap.parse_args()
    rock, rows = ROCKS[args.rock], []
    for name, (test, measure) in TESTS.items():
        default = inspect.signature(test).parameters["platen_speed"].default
        got = {}
        for speed in (default, default / 2):
            begun = time.perf_counter()
            got[speed] = measure(rock, speed), time.perf_counter() - begun
        (fast, fast_s), (slow, slow_s) = got[default], got[default / 2]
        rows.append({"test": name, "platen_speed_m_per_s": default, "at_default": fast, "at_half": slow,
                     "largest_relative_change": max(_change(slow[k], fast[k]) for k in fast if k not in UNJUDGED),
                     "wall_s": [fast_s, slow_s]})
        print(json.dumps(rows[-1]), flush=True)
    with open(args.out, "w") as f:
        json.dump({"command": f"python benchmarks/rates.py --rock {args.rock}", "rock": rock.name, "rows": rows}, f, indent=2)


if __name__ == "__main__":
    main()
