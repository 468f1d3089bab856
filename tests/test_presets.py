"""The calibrated presets on the specimens they were calibrated on (the paper's sizes, packings
0, 1, 2, and Brazilian disks 0 to 11, each value the mean over them, as a lab averages its
specimens): they reproduce the macro values they carry, and meet the paper's Table 2 within 10 %
(issue 3).

Table 2's cohesion is the Mohr-Coulomb line of slope phi through the UCS (its c, phi and UCS obey
c = UCS (1 - sin phi)/(2 cos phi) to four digits), so the preset's is measured the same way."""

import multiprocessing
from concurrent.futures import ProcessPoolExecutor

import numpy as np
import pytest

import smsdem as sd
from smsdem import lab
from smsdem.calibrate import DISKS_PER_SPECIMEN, lab_values
from smsdem.materials import TABLE_2

PRESETS = {"black": sd.BLACK, "white": sd.WHITE}


@pytest.fixture(scope="module")
def measured():
    """Every preset's lab values on its calibration specimens, measured once, two tests at a time (in
    spawned workers: a child forked after the core's thread pool started would wait on its locks)."""
    with ProcessPoolExecutor(max_workers=2, mp_context=multiprocessing.get_context("spawn")) as pool:
        return {name: lab_values(rock, executor=pool) for name, rock in PRESETS.items()}


@pytest.mark.parametrize("name", PRESETS)
def test_preset_reproduces_the_macro_values_it_carries(name, measured):
    for key, recorded in PRESETS[name].macro.items():
        assert measured[name][key] == pytest.approx(recorded, rel=0.01), key


@pytest.mark.parametrize("name, key", [(name, key) for name in PRESETS for key in TABLE_2[name]])
def test_preset_meets_table_2_within_10_percent(name, key, measured):
    assert measured[name][key] == pytest.approx(TABLE_2[name][key], rel=0.10)


@pytest.mark.parametrize("name", PRESETS)
def test_the_uniaxial_test_is_slow_enough_that_halving_the_rate_moves_the_ucs_less_than_3_percent(name):
    default = lab.uniaxial_compression.__kwdefaults__["platen_speed"]
    at_default, at_half = (lab.uniaxial_compression(PRESETS[name], seed=0, platen_speed=v).ucs_pa
                           for v in (default, default / 2))
    assert at_half == pytest.approx(at_default, rel=0.03)


def test_the_brazilian_test_is_slow_enough_that_halving_the_rate_moves_the_tensile_strength_less_than_3_percent():
    rock = sd.BLACK
    # The tensile strength as the preset carries it, the mean over its twelve disks: one disk's is
    # not rate-independent but chaotic. Which grain a jaw seats on and where the split runs change
    # with any perturbation, the rate among them, and packing 0's strength moves by up to 80 %
    # either way, not monotonically, at every rate tried (benchmarks/RESULTS.md, "A seating drop
    # is not the split"). BLACK's alone: WHITE's disks scatter so much more (the paired
    # difference's standard error is 12.7 % over twelve) that 3 % cannot be judged on them.
    default = lab.brazilian.__kwdefaults__["platen_speed"]
    disks = range(3 * DISKS_PER_SPECIMEN)
    at_default, at_half = (np.mean([lab.brazilian(rock, seed=k, platen_speed=v).tensile_strength_pa for k in disks])
                           for v in (default, default / 2))
    assert at_half == pytest.approx(at_default, rel=0.03)
