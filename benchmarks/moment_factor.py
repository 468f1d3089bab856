"""How the parallel bond's moment factor beta (its share of the bending stress in the tensile test,
physics.md section 1) moves the UCS, the Brazilian tensile strength and their ratio for BLACK,
paper-size specimens, seed 0 (issue 3: the white preset needs UCS/T = 9.1).

    python benchmarks/moment_factor.py
"""

import dataclasses
import json
import time

import smsdem as sd
from smsdem.lab import brazilian, uniaxial_compression

for beta in (1.0, 0.5, 0.2):
    rock = dataclasses.replace(sd.BLACK, bond=dataclasses.replace(sd.BLACK.bond, moment_factor=beta))
    begun = time.perf_counter()
    u, b = uniaxial_compression(rock, seed=0), brazilian(rock, seed=0)
    print(json.dumps({"moment_factor": beta, "ucs_mpa": u.ucs_pa / 1e6, "tensile_mpa": b.tensile_strength_pa / 1e6,
                      "ucs_over_tensile": u.ucs_pa / b.tensile_strength_pa, "young_modulus_gpa": u.young_modulus_pa / 1e9,
                      "wall_s": time.perf_counter() - begun}), flush=True)
