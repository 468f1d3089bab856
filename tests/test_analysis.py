"""The analysis of a cut's records, on hand-built inputs with known answers: the force peaks of a
saw tooth, the tool's work, the specific energy, the damage before engagement, fragments of a
bond graph, the median chip, the cumulative cracks and where the work went (physics.md section 5)."""

import numpy as np
import pytest

import smsdem as sd
from smsdem import analysis
from conftest import DENSITY, R


def saw_tooth(teeth: int, per_tooth: int = 50, peak: float = 10e3):
    """A force that ramps from 0.2 peak up to `peak` and drops, `teeth` times (N/m)."""
    ramp = np.linspace(0.2 * peak, peak, per_tooth)
    return np.tile(ramp, teeth)


def test_peaks_of_a_saw_tooth_are_its_teeth():
    fx = saw_tooth(7)
    # A little noise must not add peaks: it is far below the prominence threshold.
    noisy = fx + 50.0 * np.sin(np.arange(len(fx)) * 2.1)
    peaks = analysis.force_peaks(noisy, np.ones(len(fx), bool))
    # The last tooth has no drop after it, so it is not a peak; the other six are.
    assert len(peaks) == 6
    assert np.allclose(fx[peaks], 10e3, rtol=0.01)


def test_peaks_only_inside_the_engaged_records():
    fx = saw_tooth(6)
    mask = np.zeros(len(fx), bool)
    mask[100:] = True  # the first two teeth happen before engagement
    peaks = analysis.force_peaks(fx, mask)
    assert len(peaks) == 3 and peaks.min() >= 100


def test_the_tool_work_integrates_each_records_force_over_its_stretch_of_advance():
    # A settling record at rest (no work), 5 kN/m over the first 10 mm, 10 kN/m over the next 20:
    # 50 + 200 J/m.
    assert analysis.tool_work(np.array([7e3, 5e3, 10e3]), np.array([0.0, 0.01, 0.03])) == pytest.approx(250.0)
    assert analysis.tool_work(np.zeros(0), np.zeros(0)) == 0.0


def test_specific_energy_is_the_work_per_removed_area():
    # 2 kJ/m of work (20 kN/m over 0.1 m) removing 1.5e-3 m^2 (15 mm deep): 1.33 MJ/m^3.
    assert analysis.specific_energy(2e3, 1.5e-3) == pytest.approx(1.3333e6, rel=1e-4)
    assert np.isnan(analysis.specific_energy(2e3, 0.0))


def test_the_startup_damage_is_the_cracks_before_the_cut_engaged_and_the_deepest_of_them():
    distance = np.array([0.001, 0.002, 0.005])  # m of the tool's advance at each crack
    y = np.array([0.009, 0.004, 0.001])  # m
    assert analysis.startup_damage(distance, y, engage_distance=0.003, surface=0.01) == (2, pytest.approx(0.006))
    count, depth = analysis.startup_damage(distance, y, engage_distance=0.0005, surface=0.01)
    assert count == 0 and np.isnan(depth)


def test_fragments_of_a_hand_built_bond_graph():
    # Particles 0-3 form the main body (3 is fixed); 4-5 a chip; 6 a single loose grain.
    pairs = np.array([[0, 1], [1, 2], [2, 3], [3, 4], [4, 5], [5, 6]])
    intact = np.array([True, True, True, False, True, False])
    labels = analysis.fragment_labels(7, pairs, intact)
    assert labels.tolist() == [0, 0, 0, 0, 1, 1, 2]
    radii = np.array([1.0, 1.0, 1.0, 1.0, 2.0, 1.0, 0.5]) * 1e-3
    fixed = np.array([False, False, False, True, False, False, False])
    x = np.column_stack([np.arange(7) * 2e-3, np.zeros(7)])
    f = analysis.fragments(labels, radii, fixed, x)
    assert f["main_body_label"] == 0
    assert f["main_body_area"] == pytest.approx(4 * np.pi * 1e-6)
    assert f["label"].tolist() == [1, 2]  # largest first
    assert f["particles"].tolist() == [2, 1]
    assert f["area"] == pytest.approx([np.pi * 5e-6, np.pi * 0.25e-6])
    # The chip's centroid is weighted by the disk areas: 4:1 towards particle 4.
    assert f["centroid"][0] == pytest.approx([(4 * 8e-3 + 10e-3) / 5, 0.0])
    # The fixed edge cut in two by a crack: both parts are the main body, neither a chip.
    fixed[6] = True
    assert analysis.on_chips(labels, fixed).tolist() == [False] * 4 + [True, True, False]
    f = analysis.fragments(labels, radii, fixed, x)
    assert f["label"].tolist() == [1] and f["main_body_area"] == pytest.approx(4.25 * np.pi * 1e-6)


def test_a_chip_cracked_free_where_it_lies_is_in_place_and_one_pushed_off_is_not():
    # Main body 0-1 (1 fixed), chip 2-3, single grain 4; labels 1 and 3 are no particle's.
    labels = np.array([0, 0, 2, 2, 4])
    radii = np.array([1.0, 1.0, 2.0, 1.0, 1.0]) * 1e-3
    fixed = np.array([False, True, False, False, False])
    start = np.column_stack([np.arange(5) * 4e-3, np.zeros(5)])
    end = start.copy()
    end[2] += [3e-3, 4e-3]  # 5 mm
    end[3] += [0.0, 1e-3]
    end[4] += [0.5e-3, 0.0]  # 0.5 mm, under half the mean radius of 1.2 mm
    f = analysis.fragments(labels, radii, fixed, end, start)
    assert f["label"].tolist() == [2, 4], "a label no particle holds is no chip"
    # The chip's grains moved 5 and 1 mm, weighted by their areas 4:1.
    assert f["displacement"] == pytest.approx([(4 * 5e-3 + 1e-3) / 5, 0.5e-3])
    assert f["in_place"].tolist() == [False, True]  # 0.5 mm is under half the mean radius, 1.2 mm


def test_fragment_labels_refuse_a_pair_outside_the_particles():
    with pytest.raises(ValueError, match="pairs: pair 0"):
        analysis.fragment_labels(2, np.array([[0, 5]]), np.array([True]))


def test_the_area_weighted_median_chip_is_where_half_the_removed_area_lies():
    # One 12 mm^2 chip and ten 1 mm^2 grains: the plain median is a grain, d50 the chip.
    areas = np.array([12.0] + [1.0] * 10) * 1e-6
    assert np.median(areas) == 1e-6
    assert analysis.area_d50(areas) == 12e-6
    assert analysis.area_d50(np.array([1.0, 1.0, 1.0, 1.0]) * 1e-6) == 1e-6
    assert np.isnan(analysis.area_d50(np.zeros(0)))


def test_cumulative_cracks_count_by_mode():
    cracks = np.zeros(3, dtype=sd.records.CRACK_DTYPE)
    cracks["time"] = [1.0, 2.0, 3.0]
    cracks["mode"] = ["tensile", "shear", "tensile"]
    c = analysis.cumulative_cracks(cracks, np.array([0.5, 2.0, 5.0]))
    assert c["tensile"].tolist() == [0, 1, 2]
    assert c["shear"].tolist() == [0, 1, 1]
    assert c["total"].tolist() == [0, 2, 3]


# -- the cutting case ----------------------------------------------------------------------------


@pytest.mark.parametrize("alpha", [0.0, 0.4])
def test_a_wall_striking_a_free_disk_puts_its_work_into_the_disk_and_the_damping(alpha):
    # A rigid wall at v = 0.1 m/s bounces a disk at rest off it. The local damping scales the
    # contact force by 1 - alpha while the force and the disk's velocity agree (throughout), a
    # softer spring in the wall's frame: the disk still leaves at 2 v, with the impulse 2 m v,
    # which takes the wall's force an impulse 2 m v / (1 - alpha). The wall's work is v times that,
    # 2 m v^2 / (1 - alpha): the disk keeps 1 - alpha of it, the damping takes alpha, no other sink any.
    contact = sd.LinearContact(modulus=1e8, friction=0.0)
    probe = sd.Simulation.from_particles([[0.0, 0.0]], [R], density=DENSITY, contact=contact)
    # A twentieth of the critical step: the leapfrog's ledger closes to about 1e-4 of the work.
    sim = sd.Simulation.from_particles([[0.0, 0.0]], [R], density=DENSITY, contact=contact, damping=alpha,
                                       dt=probe.critical_dt / 20)
    sim.add_wall([[-R - 1e-6, -2 * R], [-R - 1e-6, 2 * R]], velocity=(0.1, 0.0))
    sim.run(2e-4)
    e = sim.energy
    shares = analysis.work_shares(e)
    assert sim.velocities[0, 0] == pytest.approx(0.2, rel=1e-3)
    assert e["boundary_work"] == pytest.approx(2 * sim.masses[0] * 0.1**2 / (1 - alpha), rel=1e-3)
    assert shares["damping"] == pytest.approx(alpha, abs=1e-3)
    assert shares["stored"] * e["boundary_work"] == pytest.approx(e["kinetic"], rel=1e-9)
    assert shares["stored"] == pytest.approx(1 - alpha, abs=1e-3)
    assert shares["friction"] == shares["bond_break"] == shares["pore_water"] == 0.0
    assert abs(shares["ledger_balance"]) < 1e-3


def test_the_pore_water_s_share_is_the_work_done_against_its_pressure():
    # The core books the pressure's work on the grains (fluid_work): the water took its negative.
    ledger = {"kinetic": 1.0, "strain_contact": 2.0, "strain_bond": 0.0, "damping": 30.0, "friction": 40.0,
              "bond_break": 2.0, "boundary_work": 100.0, "fluid_work": -26.0, "balance": 1.0}
    shares = analysis.work_shares(ledger)
    assert shares == pytest.approx({"damping": 0.30, "friction": 0.40, "bond_break": 0.02, "pore_water": 0.26,
                                    "stored": 0.03, "ledger_balance": 0.01})
    assert sum(shares[k] for k in analysis.WORK_SINKS) == pytest.approx(1.0 + shares["ledger_balance"])
    assert analysis.work_shares({**ledger, "boundary_work": 0.0}) is None and analysis.work_shares(None) is None
