"""Young's modulus and Poisson's ratio of the presets read two ways in the uniaxial test: from the
platens' closure (what the presets are calibrated on) and between two bands of particles inside
the specimen, as an extensometer reads them. Paper-size specimens (25 x 50 mm), seeds 0-2, and
half-size ones (12.5 x 25 mm), seed 0: how much of the platen strain is the platens' contacts and
the specimen's ends, and whether either reading depends on the specimen's size.

    python benchmarks/gauge_modulus.py --out benchmarks/gauge-modulus.json
"""

import argparse
import json

import smsdem as sd
from smsdem.lab import uniaxial_compression

SIZES = [(0.025, 0.05, seed) for seed in (0, 1, 2)] + [(0.0125, 0.025, 0)]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", required=True, help="JSON file for the rows")
    args = parser.parse_args()
    rows = []
    for rock in (sd.BLACK, sd.WHITE):
        for width, height, seed in SIZES:
            u = uniaxial_compression(rock, width=width, height=height, seed=seed)
            rows.append({"rock": rock.name, "width_mm": width * 1e3, "height_mm": height * 1e3, "seed": seed,
                         "ucs_mpa": u.ucs_pa / 1e6, "young_modulus_gpa": u.young_modulus_pa / 1e9,
                         "young_modulus_gauge_gpa": u.young_modulus_gauge_pa / 1e9, "poisson_ratio": u.poisson_ratio,
                         "poisson_ratio_gauge": u.poisson_ratio_gauge})
            print(json.dumps(rows[-1]), flush=True)
    with open(args.out, "w") as f:
        json.dump(rows, f, indent=1)


if __name__ == "__main__":
    main()
