"""Specimens: dense, seeded packings with no floaters and little locked-in stress, bonded with the
rock's mixed bonds."""

import numpy as np
import pytest

import smsdem as sd


@pytest.fixture(scope="module")
def block():
    return sd.Specimen.rectangle(0.012, 0.024, sd.PAPER_BLACK, seed=3)


def test_packing_is_seeded(block):
    again = sd.Specimen.rectangle(0.012, 0.024, sd.PAPER_BLACK, seed=3)
    np.testing.assert_array_equal(again.positions, block.positions)
    np.testing.assert_array_equal(again.soft, block.soft)
    other = sd.Specimen.rectangle(0.012, 0.024, sd.PAPER_BLACK, seed=4)
    assert len(other) != len(block) or not np.array_equal(other.positions, block.positions)


def test_dense_with_no_floaters_and_little_locked_in_stress(block):
    rock = block.rock
    contacts = sd.specimen.contact_counts(block.positions, block.radii, block.outline, rock.bond_gap)
    assert contacts.min() >= 3, "no floaters: every particle has 3 contacts, the container's sides counted"
    assert 0.12 < block.porosity < 0.25
    # Overlaps are relieved to a mean strain of 1e-4: the stress they hold is of order E* 1e-4.
    assert 0 < block.locked_in_stress < 1e-4 * rock.contact.modulus
    assert block.radii.min() >= 0.97 * rock.r_min and block.radii.max() <= rock.r_max
    x, r = block.positions, block.radii
    assert (x - r[:, None] >= -1e-5).all() and (x[:, 0] + r <= 0.012 + 1e-5).all() and (x[:, 1] + r <= 0.024 + 1e-5).all()


def test_soft_fraction_and_mixed_bonds(block):
    assert abs(block.soft.mean() - block.rock.soft_fraction) < 0.08
    sim = block.simulation()
    assert len(sim.bonds) == len(block.bond_pairs)
    np.testing.assert_array_equal(sim.soft, block.soft)


def test_a_rock_of_one_s_own_laws_has_hard_bonds_unless_it_asks_for_mixed_ones():
    # A PFC user's rock, given its laws alone, had the paper's 40 % soft grains: two bonds in
    # three 20 times weaker, its UCS 14 times under the same rock's without them.
    mine = sd.Rock(name="mine", density=2700.0, contact=sd.PAPER_BLACK.contact, bond=sd.PAPER_BLACK.bond)
    block = sd.Specimen.rectangle(0.012, 0.012, mine, seed=3)
    assert mine.soft_fraction == 0 and not block.soft.any() and len(block.bond_pairs) > 0
    assert not sd.mixed_bonds.soft_bonds(block.bond_pairs, block.soft, mine.soft_rule).any()
    assert sd.PAPER_BLACK.soft_fraction == 0.4  # the paper's rocks keep their mixed bonds


def test_disk_specimen_stays_inside_its_circle():
    disk = sd.Specimen.disk(0.012, sd.PAPER_BLACK, seed=1)
    reach = np.linalg.norm(disk.positions, axis=1) + disk.radii
    assert reach.max() <= 0.006 + 1e-5
    assert sd.specimen.contact_counts(disk.positions, disk.radii, disk.outline, disk.rock.bond_gap).min() >= 3


def test_a_specimen_too_small_for_the_grains_is_refused_naming_the_dimension():
    with pytest.raises(ValueError, match=r"^width: 0.004 m is under four diameters of the rock's largest disks "
                                         r"\(radius 0.00075 m\); at least 0.006 m"):
        sd.Specimen.rectangle(0.004, 0.02, sd.PAPER_BLACK)
    with pytest.raises(ValueError, match=r"^diameter: 0.005 m is under four diameters"):
        sd.Specimen.disk(0.005, sd.PAPER_BLACK)
    with pytest.raises(ValueError, match=r"^outline: .* too small for disks of radius up to 0.00075 m"):
        sd.Specimen.pack(sd.specimen.rectangle_outline(0.004, 0.02), sd.PAPER_BLACK)


def test_a_misspelt_packing_keyword_is_told_as_the_specimen_s_with_those_it_takes():
    with pytest.raises(TypeError, match=r"^unexpected keyword argument 'sed': a specimen takes seed and the packing's "
                                        r"porosity, stages, "):
        sd.Specimen.rectangle(0.01, 0.01, sd.BLACK, sed=1)
    with pytest.raises(TypeError, match=r"^unexpected keyword arguments 'poro', 'r_min'"):
        sd.Specimen.disk(0.01, sd.BLACK, poro=0.1, r_min=1e-4)


def test_a_rock_is_a_preset_or_its_name():
    by_name = sd.Specimen.rectangle(0.012, 0.006, "black", seed=3)
    assert by_name.rock is sd.BLACK
    np.testing.assert_array_equal(by_name.positions, sd.Specimen.rectangle(0.012, 0.006, sd.BLACK, seed=3).positions)
    with pytest.raises(ValueError, match=r"^rock: one of black, paper-black, paper-white, white, a rock file \(\.json or "
                                         r"\.toml, as smsdem calibrate writes\) or a smsdem\.Rock, got 'blak'$"):
        sd.Specimen.rectangle(0.012, 0.006, "blak")


def test_specimens_list_their_particles_in_spatial_order():
    spec = sd.Specimen.rectangle(0.04, 0.016, sd.BLACK, seed=2)
    i, j = spec.bond_pairs.T
    # Bonded neighbours sit close in memory: a random order would put them n/3 apart on average.
    assert np.abs(i - j).mean() < 0.05 * len(spec)
    order = sd.specimen.spatial_order(spec.positions, 0.003)
    assert sorted(order) == list(range(len(spec)))


def test_the_packing_shows_its_stage_when_asked_and_packs_the_same(capsys):
    quiet = sd.Specimen.rectangle(0.012, 0.006, "black", seed=3)
    capsys.readouterr()
    shown = sd.Specimen.rectangle(0.012, 0.006, "black", seed=3, progress=True)
    out = capsys.readouterr().err  # progress on stderr
    np.testing.assert_array_equal(shown.positions, quiet.positions)
    # Not a terminal: the first line and the last, then the line ended.
    assert out.startswith("packing ") and " disks: growing them, stage 1 of 8\n" in out
    assert out.endswith(" disks: relieving their overlaps   \n")
    with pytest.raises(ValueError, match=r"^progress: true or false, got 'yes'"):
        sd.Specimen.rectangle(0.012, 0.006, "black", progress="yes")


def test_a_bond_gap_of_zero_bonds_every_touching_pair_of_a_lattice():
    # Touching in exact arithmetic, a lattice's neighbours fell either side of touching by
    # rounding: a gap of 0 bonded 82 of 261 pairs (a user review).
    x = sd.hexagonal_lattice(10, 10, 1e-3)
    sim = sd.Simulation.from_particles(x, np.full(len(x), 1e-3), density=2700.0, contact=sd.PAPER_BLACK.contact,
                                       bond=sd.PAPER_BLACK.bond, bond_gap=0.0)
    d = np.linalg.norm(x[:, None] - x[None], axis=-1)
    assert len(sim.bonds) == np.count_nonzero(np.triu(np.isclose(d, 2e-3, rtol=1e-12), 1)) == 261
