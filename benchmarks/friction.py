"""Which micro parameters move BLACK's Mohr-Coulomb envelope (issue 3: the preset gives c = 15.6 MPa
and phi = 11.2 deg against Table 2's 9.31 MPa and 32.19 deg): the contact friction, and the bond's
cohesion with its friction angle (BLACK's bonds, cohesion 2.9 times their tensile strength, never
break in shear). Paper-size specimens, seed 0; biaxial at 2 and 10 MPa, whose two peaks fix c and
phi; UCS and Brazilian tensile strength beside them, since any change must keep those.

    python benchmarks/friction.py [--out benchmarks/friction.json]
    python benchmarks/friction.py --grid --out benchmarks/friction-grid.json

--grid maps the bond cohesion over its tensile strength against phi_b instead: their ratio and
angle (not the strength level, which scales the UCS, T and c together) set UCS/T and phi.
"""

import argparse
import dataclasses
import json
import time

import smsdem as sd
from smsdem.lab import biaxial, brazilian, uniaxial_compression

T = sd.BLACK.bond.tensile_strength
VARIANTS = {
    "BLACK": {},
    "contact friction 1.0": {"contact": {"friction": 1.0}},
    "bond cohesion = tensile, phi_b 30": {"bond": {"cohesion": T, "friction_angle": 30.0}},
    "bond cohesion = 0.5 tensile, phi_b 30": {"bond": {"cohesion": 0.5 * T, "friction_angle": 30.0}},
}

GRID = {f"cohesion {ratio} tensile, phi_b {phi:g}": {"bond": {"cohesion": ratio * T, "friction_angle": phi}}
        for ratio in (1.0, 2.9, 5.0) for phi in (0.0, 15.0, 30.0)}


def variant(changes):
    parts = {k: dataclasses.replace(getattr(sd.BLACK, k), **v) for k, v in changes.items()}
    return dataclasses.replace(sd.BLACK, macro={}, **parts)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default="benchmarks/friction.json")
    ap.add_argument("--grid", action="store_true", help="the grid of shear-capable bonds instead of the four variants")
    args = ap.parse_args()
    rows = []
    for name, changes in (GRID if args.grid else VARIANTS).items():
        rock, begun = variant(changes), time.perf_counter()
        u, b, bi = uniaxial_compression(rock, seed=0), brazilian(rock, seed=0), biaxial(rock, (2e6, 10e6), seed=0)
        rows.append({"variant": name, "ucs_mpa": u.ucs_pa / 1e6, "tensile_mpa": b.tensile_strength_pa / 1e6,
                     "young_modulus_gpa": u.young_modulus_pa / 1e9, "peaks_mpa": [p / 1e6 for p in bi.peak_stress_pa],
                     "cohesion_mpa": bi.fit.cohesion_pa / 1e6 if bi.fit else None,
                     "friction_angle_deg": bi.fit.friction_angle_deg if bi.fit else None,
                     "wall_s": time.perf_counter() - begun})
        print(json.dumps(rows[-1]), flush=True)
    with open(args.out, "w") as f:
        command = "python benchmarks/friction.py" + (" --grid" if args.grid else "")
        json.dump({"command": command, "rows": rows}, f, indent=2)


if __name__ == "__main__":
    main()
