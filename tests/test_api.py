"""The Python API: construction, read-only state, structured records, walls, bonding options."""

import numpy as np
import pytest

import smsdem as sd
from conftest import DENSITY, R, lattice_block


def test_state_arrays_are_read_only_copies_with_documented_shapes(contact):
    x, r = lattice_block(5, 4)
    sim = sd.Simulation.from_particles(x, r, density=DENSITY, contact=contact)
    assert len(sim) == 20
    assert sim.positions.shape == (20, 2) and sim.velocities.shape == (20, 2)
    assert sim.angular_velocities.shape == (20,) and sim.radii.shape == (20,)
    np.testing.assert_array_equal(sim.positions, x)
    np.testing.assert_allclose(sim.masses, DENSITY * np.pi * r**2)
    with pytest.raises(ValueError):
        sim.positions[0, 0] = 1.0
    assert 0 < sim.dt <= sim.critical_dt
    assert sim.dt == pytest.approx(0.8 * sim.critical_dt)
    assert sim.time == 0.0 and sim.steps == 0


def test_bond_gap_bonds_touching_neighbours_and_reports_bond_records(contact, bond):
    x, r = lattice_block(6, 5)
    sim = sd.Simulation.from_particles(x, r, density=DENSITY, contact=contact, bond=bond, bond_gap=1e-9)
    b = sim.bonds
    assert b.dtype.names == ("i", "j", "intact", "normal_force", "shear_force", "moment")
    # A hexagonal lattice of c x r disks has 3 c r - 2 c - 2 r + 1 nearest-neighbour pairs.
    assert len(b) == 3 * 6 * 5 - 2 * 6 - 2 * 5 + 1
    assert b["intact"].all() and (b["i"] < b["j"]).all()
    explicit = sd.Simulation.from_particles(
        x, r, density=DENSITY, contact=contact, bond=bond, bond_pairs=np.column_stack([b["i"], b["j"]])
    )
    assert len(explicit.bonds) == len(b)


def test_step_and_run_advance_time_by_whole_steps(contact):
    x, r = lattice_block(4, 4)
    sim = sd.Simulation.from_particles(x, r, density=DENSITY, contact=contact, dt=1e-7)
    sim.step(10)
    assert sim.steps == 10 and sim.time == pytest.approx(1e-6)
    sim.run(2.5e-6)
    assert sim.steps == 35
    sim.run(1e-6, progress=True)
    assert sim.steps == 45


def test_wall_pushes_particles_and_reports_its_reaction(contact):
    x = np.array([[0.0, R]])
    sim = sd.Simulation.from_particles(x, [R], density=DENSITY, contact=contact, damping=0.0)
    floor = sim.add_wall([[-0.01, 0.0], [0.01, 0.0]], velocity=(0.0, 0.1))
    sim.step(2000)
    # The floor moving up has met the disk and pushed it up; the disk pushes the floor down. An
    # elastic bounce off a wall of infinite mass leaves at twice the wall's speed (2 % off at the
    # default step, which resolves the contact in some twenty steps).
    assert sim.velocities[0, 1] == pytest.approx(0.2, rel=0.03)
    assert floor.displacement[1] == pytest.approx(0.1 * sim.time)
    h = floor.history
    assert h.dtype.names == ("time", "dx", "dy", "fx", "fy")
    assert len(h) == 2000 and (h["fy"] <= 0).all() and h["fy"].min() < 0
    floor.velocity = (0.0, 0.0)
    assert tuple(floor.velocity) == (0.0, 0.0)
    assert sim.walls[0].index == 0


def test_soft_particles_weaken_the_bonds_that_touch_them(contact):
    x = np.array([[0.0, 0.0], [2 * R, 0.0], [4 * R, 0.0]])
    bond = sd.ParallelBond(modulus=10e9, tensile_strength=10e6, cohesion=5e6)
    v = 1e-3
    sim = sd.Simulation.from_particles(
        x, [R, R, R], density=DENSITY, contact=contact, bond=bond, bond_pairs=[[0, 1], [1, 2]],
        fixed=[True, True, True], velocities=[[0, 0], [0, 0], [v, 0]], soft=[False, False, True], soft_factor=0.05,
    )
    expected = 0.05 * 10e6 * 2 * R / (10e9 * v)
    sim.run(1.1 * expected)
    c = sim.cracks
    assert list(c["mode"]) == ["tensile"] and (c["i"][0], c["j"][0]) == (1, 2)
    assert abs(c["time"][0] - expected) <= sim.dt
    assert sim.bonds["intact"].tolist() == [True, False]
    assert sim.soft.tolist() == [False, False, True]


def test_energy_ledger_names_every_term(contact):
    x, r = lattice_block(3, 3)
    sim = sd.Simulation.from_particles(x, r, density=DENSITY, contact=contact, velocities=np.full((9, 2), 0.01))
    e = sim.energy
    assert set(e) == {
        "kinetic", "strain_contact", "strain_bond", "damping", "friction", "bond_break", "boundary_work", "fluid_work", "balance",
    }
    assert e["kinetic"] == pytest.approx(0.5 * sim.masses.sum() * 2e-4)


def test_stage_times_cover_every_stage(contact):
    x, r = lattice_block(4, 4)
    sim = sd.Simulation.from_particles(x, r, density=DENSITY, contact=contact)
    sim.step(5)
    t = sim.stage_times
    assert set(t) == {"neighbours", "pairs", "sums", "motion", "fluid", "records"}
    assert all(v >= 0 for v in t.values()) and sum(t.values()) > 0


def test_wedge_polygon_has_the_papers_faces():
    w = sd.tools.wedge_polygon([0.0, 0.0], length=0.04, rake_angle=15, tip_angle=60)
    rake, clearance = w[1] - w[0], w[2] - w[0]
    # Rake face 15 degrees back from the vertical, clearance face 15 degrees above the horizontal
    # behind the tip: the axis between them is at 45 degrees to the surface.
    assert np.degrees(np.arctan2(-rake[0], rake[1])) == pytest.approx(15)
    assert np.degrees(np.arctan2(clearance[1], -clearance[0])) == pytest.approx(15)
    assert np.linalg.norm(rake) == pytest.approx(0.04) and np.linalg.norm(clearance) == pytest.approx(0.04)


def test_bonds_are_listed_by_pair_whatever_the_input_order(contact, bond):
    x, r = lattice_block(4, 1)
    sim = sd.Simulation.from_particles(x, r, density=DENSITY, contact=contact, bond=bond, bond_pairs=[[3, 2], [0, 1], [2, 1]])
    assert sim.bonds[["i", "j"]].tolist() == [(0, 1), (1, 2), (2, 3)]


def test_the_submodules_the_readme_names_are_attributes_after_import_smsdem():
    # Imported on first use: `import smsdem` alone loads no matplotlib.
    assert callable(sd.strength.mohr_coulomb_cohesion) and callable(sd.calibrate.lab_values) and callable(sd.lab_figures.save_lab_figures)
    with pytest.raises(AttributeError, match="no attribute 'nothing'"):
        sd.nothing


def test_cutter_wedge_documents_every_parameter():
    import inspect

    doc = sd.Cutter.wedge.__doc__
    assert all(f"`{name}`" in doc for name in inspect.signature(sd.Cutter.wedge).parameters)
    assert "dimensionless" in doc


def test_a_specimen_reads_as_its_rock_counts_size_and_porosity():
    block = sd.Specimen.rectangle(0.012, 0.006, "black", seed=1)
    text = repr(block)
    assert text == (f"Specimen(rock='black', {len(block)} particles, {len(block.bond_pairs)} bonds, outline 0.012 x 0.006 m, "
                    f"porosity {block.porosity:.3f})")
