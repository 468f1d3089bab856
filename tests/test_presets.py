"""The calibrated presets on the specimens they were calibrated on (the paper's sizes, seed 0): they
meet the paper's Table 2 within 10 % and reproduce the macro values they carry.

Another packing seed moves the UCS by up to a quarter (seed 1 gives 25.6 MPa for BLACK), so a
calibration that holds for any specimen must average over seeds; that is still to do (issue 3)."""

import pytest

import smsdem as sd
from smsdem import lab

TABLE_2 = {
    "black": {"ucs_pa": 33.73e6, "tensile_strength_pa": 3.84e6, "young_modulus_pa": 9.85e9},
}


@pytest.mark.parametrize("name, rock", [("black", sd.BLACK)])
def test_preset_meets_table_2_on_its_calibration_specimens(name, rock):
    u = lab.uniaxial_compression(rock, seed=0)
    t = lab.brazilian(rock, seed=0)
    got = {"ucs_pa": u.ucs_pa, "tensile_strength_pa": t.tensile_strength_pa, "young_modulus_pa": u.young_modulus_pa}
    for key, target in TABLE_2[name].items():
        assert got[key] == pytest.approx(target, rel=0.10), key
        assert got[key] == pytest.approx(rock.macro[key], rel=0.01), f"the preset's recorded {key}"
