"""The calibrated presets on the specimens they were calibrated on (the paper's sizes, seed 0): they
meet the paper's Table 2 within 10 % and reproduce the macro values they carry.

Table 2's cohesion is the Mohr-Coulomb line of slope phi through the UCS (its c, phi and UCS obey
c = UCS (1 - sin phi)/(2 cos phi) to four digits), so the preset's is measured the same way.
Another packing seed moves the UCS by up to a third (seeds 1 and 2 give 25.6 and 21.7 MPa for
BLACK): averaged over three packings the search cannot meet UCS/T and phi together (issue 3)."""

import pytest

import smsdem as sd
from smsdem import lab

TABLE_2 = {
    "black": {"ucs_pa": 33.73e6, "tensile_strength_pa": 3.84e6, "young_modulus_pa": 9.85e9, "cohesion_pa": 9.31e6,
              "friction_angle_deg": 32.19},
}


@pytest.mark.parametrize("name, rock", [("black", sd.BLACK)])
def test_preset_meets_table_2_on_its_calibration_specimens(name, rock):
    u = lab.uniaxial_compression(rock, seed=0)
    t = lab.brazilian(rock, seed=0)
    envelope = lab.biaxial(rock, seed=0).fit  # the paper's 2, 5, 8, 10 MPa
    got = {"ucs_pa": u.ucs_pa, "tensile_strength_pa": t.tensile_strength_pa, "young_modulus_pa": u.young_modulus_pa,
           "friction_angle_deg": envelope.friction_angle_deg,
           "cohesion_pa": lab.mohr_coulomb_cohesion(u.ucs_pa, envelope.friction_angle_deg),
           "envelope_cohesion_pa": envelope.cohesion_pa}
    for key, target in TABLE_2[name].items():
        assert got[key] == pytest.approx(target, rel=0.10), key
    for key, recorded in rock.macro.items():
        assert got[key] == pytest.approx(recorded, rel=0.01), f"the preset's recorded {key}"
