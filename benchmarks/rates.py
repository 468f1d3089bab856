"""Are the virtual lab tests slow enough? Each test of a rock at its default platen speed and at
half of it (issue 3: halving the rate must change the strength by less than 3 %). Paper-size
specimens, seed 0; biaxial at the paper's 2, 5, 8, 10 MPa.

    python benchmarks/rates.py [--rock black] [--out benchmarks/rates.json]
"""

import argparse
import inspect
import json
import time

from smsdem.materials import ROCKS
from smsdem.lab import biaxial, brazilian, uniaxial_compression

TESTS = {
    "uniaxial compression": (uniaxial_compression, lambda r: {"ucs_pa": r.ucs_pa, "young_modulus_pa": r.young_modulus_pa}),
    "brazilian": (brazilian, lambda r: {"tensile_strength_pa": r.tensile_strength_pa}),
    "biaxial": (biaxial, lambda r: {"peak_stress_pa": r.peak_stress_pa, "friction_angle_deg": r.fit.friction_angle_deg}),
}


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
    for name, (test, values) in TESTS.items():
        default = inspect.signature(test).parameters["platen_speed"].default
        got = {}
        for speed in (default, default / 2):
            begun = time.perf_counter()
            got[speed] = values(test(rock, seed=0, platen_speed=speed)), time.perf_counter() - begun
        (fast, fast_s), (slow, slow_s) = got[default], got[default / 2]
        rows.append({"test": name, "platen_speed_m_per_s": default, "at_default": fast, "at_half": slow,
                     "largest_relative_change": max(_change(slow[k], fast[k]) for k in fast if k != "friction_angle_deg"),
                     "wall_s": [fast_s, slow_s]})
        print(json.dumps(rows[-1]), flush=True)
    with open(args.out, "w") as f:
        json.dump({"command": f"python benchmarks/rates.py --rock {args.rock}", "rock": rock.name, "rows": rows}, f, indent=2)


if __name__ == "__main__":
    main()
