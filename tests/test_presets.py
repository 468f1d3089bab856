"""The calibrated presets on the specimens they were calibrated on (the paper's sizes, seed 0): they
reproduce the macro values they carry, and meet the paper's Table 2 within 10 % except where
recorded as missed (issue 3).

Table 2's cohesion is the Mohr-Coulomb line of slope phi through the UCS (its c, phi and UCS obey
c = UCS (1 - sin phi)/(2 cos phi) to four digits), so the preset's is measured the same way.
Another packing seed moves the UCS by up to a third (seeds 1 and 2 give 25.6 and 21.9 MPa for
BLACK): averaged over three packings the search cannot meet UCS/T and phi together."""

import pytest

import smsdem as sd
from smsdem import lab

TABLE_2 = {
    "black": {"ucs_pa": 33.73e6, "tensile_strength_pa": 3.84e6, "young_modulus_pa": 9.85e9, "cohesion_pa": 9.31e6,
              "friction_angle_deg": 32.19},
}
PRESETS = {"black": sd.BLACK}
#: Table 2 values a preset misses by more than 10 %, and why (benchmarks/RESULTS.md).
MISSED = {
    ("black", "tensile_strength_pa"): "the Brazilian test, rate-converged and run to the split, gives 4.40 MPa (+14.5 %): "
                                      "this mixed-bond structure's UCS/T tops out near 7.4 against Table 2's 8.78",
}


@pytest.fixture(scope="module")
def measured():
    """Every preset's lab values on its calibration specimens, measured once."""
    got = {}
    for name, rock in PRESETS.items():
        u = lab.uniaxial_compression(rock, seed=0)
        t = lab.brazilian(rock, seed=0)
        envelope = lab.biaxial(rock, seed=0).fit  # the paper's 2, 5, 8, 10 MPa
        got[name] = {"ucs_pa": u.ucs_pa, "tensile_strength_pa": t.tensile_strength_pa, "young_modulus_pa": u.young_modulus_pa,
                     "friction_angle_deg": envelope.friction_angle_deg,
                     "cohesion_pa": lab.mohr_coulomb_cohesion(u.ucs_pa, envelope.friction_angle_deg),
                     "envelope_cohesion_pa": envelope.cohesion_pa}
    return got


@pytest.mark.parametrize("name", PRESETS)
def test_preset_reproduces_the_macro_values_it_carries(name, measured):
    for key, recorded in PRESETS[name].macro.items():
        assert measured[name][key] == pytest.approx(recorded, rel=0.01), key


@pytest.mark.parametrize("name, key", [
    pytest.param(name, key, marks=[pytest.mark.xfail(strict=True, reason=MISSED[(name, key)])] if (name, key) in MISSED else [])
    for name in PRESETS for key in TABLE_2[name]
])
def test_preset_meets_table_2_within_10_percent(name, key, measured):
    assert measured[name][key] == pytest.approx(TABLE_2[name][key], rel=0.10)


def test_the_lab_tests_are_slow_enough_that_halving_the_rate_moves_the_strengths_less_than_3_percent():
    rock = sd.BLACK
    for test, key in ((lab.uniaxial_compression, "ucs_pa"), (lab.brazilian, "tensile_strength_pa")):
        default = test.__kwdefaults__["platen_speed"]
        at_default, at_half = (getattr(test(rock, seed=0, platen_speed=v), key) for v in (default, default / 2))
        assert at_half == pytest.approx(at_default, rel=0.03), key
