"""The pore fluid through the Python API: parameters with units, the paper's preset, the fields on
the particles, and the undrained response (the core's tests hold the full analytic set)."""

import numpy as np
import pytest

import smsdem as sd
from conftest import DENSITY, lattice_block

R = 0.5e-3  # the paper's smallest radius: the kernel of SEAWATER (2h = 2.8 mm) spans a few particles


def test_seawater_is_the_papers_fluid():
    f = sd.SEAWATER
    assert (f.biot_modulus, f.permeability, f.viscosity, f.biot_coefficient) == (2e9, 1e-15, 1e-3, 1.0)
    assert f.smoothing_length == 1.4e-3 and f.diffusivity == pytest.approx(2e-3)
    assert f.cavitation and f.boundary == "divergence" and f.diffusion == "consistent"
    assert f.boundary_threshold == 1.5
    assert sd.PoreFluid(boundary="count").boundary_threshold == 0.75


@pytest.mark.parametrize(
    "kw, name",
    [
        ({"biot_modulus": 2.0}, "fluid.biot_modulus"),
        ({"permeability": -1e-15}, "fluid.permeability"),
        ({"viscosity": 0.0}, "fluid.viscosity"),
        ({"biot_coefficient": 1.5}, "fluid.biot_coefficient"),
        ({"smoothing_length": np.nan}, "fluid.smoothing_length"),
        ({"boundary": "normals"}, "fluid.boundary"),
        ({"diffusion": "fast"}, "fluid.diffusion"),
        ({"interval": 0}, "fluid.interval"),
        ({"crack_drainage": "yes"}, "fluid.crack_drainage"),
    ],
)
def test_bad_fluid_parameters_are_refused(kw, name):
    with pytest.raises(ValueError, match=rf"^{name}"):
        sd.PoreFluid(**kw)


def test_dry_simulation_has_no_pore_fields(contact):
    x, r = lattice_block(4, 4)
    sim = sd.Simulation.from_particles(x, r, density=DENSITY, contact=contact)
    assert sim.pore_pressure is None and sim.boundary is None and sim.fluid_force is None
    with pytest.raises(ValueError, match="^pore_pressure: the simulation has no pore fluid"):
        sim.set_pore_pressure(np.zeros(len(x)))


def test_wet_block_starts_at_ambient_with_its_outer_row_on_the_free_surface(contact, backend):
    cols, rows = 20, 11
    x, r = lattice_block(cols, rows, radius=R)
    sim = sd.Simulation.from_particles(x, r, density=DENSITY, contact=contact, fluid=sd.SEAWATER, ambient_pressure=20e6,
                                       fixed=np.ones(len(x), bool), backend=backend)
    assert sim.backend.startswith(backend)
    np.testing.assert_array_equal(sim.pore_pressure, np.full(len(x), 20e6))
    col, row = np.arange(len(x)) % cols, np.arange(len(x)) // cols
    assert sim.boundary[(row == 0) | (row == rows - 1) | (col == 0)].all()
    assert not sim.boundary[(row > 1) & (row < rows - 2) & (col > 1) & (col < cols - 2)].any()
    assert sim.fluid_force.shape == (len(x), 2) and not sim.fluid_force.any()
    assert 0.0 < sim.porosity < 0.2
    np.testing.assert_allclose(sim.interpolate(np.full(len(x), 7.0)), 7.0)
    # Setting an excess: the free surface stays at ambient, the inside pushes outwards.
    sim.set_pore_pressure(np.full(len(x), 21e6))
    p = sim.pore_pressure
    assert (p[sim.boundary] == 20e6).all() and (p[~sim.boundary] == 21e6).all()
    left_inner = (col == 1) & (row > 2) & (row < rows - 3)
    assert (sim.fluid_force[left_inner, 0] < 0).all()
    # and the next update, on the backend, starts from the pressures set
    sim.step(1)
    assert (sim.pore_pressure[~sim.boundary] > 20.9e6).all()


def test_undrained_compression_raises_pressure_by_alpha_m_eps(contact, backend):
    x, r = lattice_block(24, 16, radius=R)
    c = 0.5 * (x.min(axis=0) + x.max(axis=0))
    rate = 1.0  # 1/s in each direction
    sim = sd.Simulation.from_particles(
        x, r, density=DENSITY, contact=contact, fixed=np.ones(len(x), bool), velocities=-rate * (x - c),
        fluid=sd.PoreFluid(permeability=0.0), backend=backend,
    )
    sim.run(5e-4)
    # The block's area is A0 (1 - rate t)^2, so its strain rate is -2 rate / (1 - rate t), and the
    # pressure integrates -M (alpha 1) times it: p = -M ln(A / A0) = -2 M ln(1 - rate t), about
    # 2 MPa (the small-strain -M eps_v is 5e-4 off). Exact on the lattice's interior but for the
    # rounding and the half step at which the fluid reads the velocities (1e-7 of the rate).
    inside = ~sim.boundary
    assert inside.sum() > 150
    np.testing.assert_allclose(sim.pore_pressure[inside], -2 * 2e9 * np.log(1 - rate * sim.time), rtol=1e-6)
    np.testing.assert_allclose(sim.strain_rate[inside], -2 * rate / (1 - rate * sim.time), rtol=1e-6)


def test_undrained_dilation_sucks_the_pressure_down_to_the_cavitation_floor_and_no_further(contact, backend):
    from smsdem.pore_fluid import CAVITATION_PRESSURE

    x, r = lattice_block(24, 16, radius=R)
    c = 0.5 * (x.min(axis=0) + x.max(axis=0))

    def dilated(cavitation):
        sim = sd.Simulation.from_particles(
            x, r, density=DENSITY, contact=contact, fixed=np.ones(len(x), bool), velocities=1.0 * (x - c),
            fluid=sd.PoreFluid(permeability=0.0, cavitation=cavitation), ambient_pressure=1e6, backend=backend,
        )
        sim.run(5e-4)  # undrained, -2 M ln(1 + rate t): 2 MPa of suction, more than the 1.1 MPa the water holds
        return sim.pore_pressure[~sim.boundary], sim.time

    assert (dilated(True)[0] == CAVITATION_PRESSURE).all()
    free, t = dilated(False)
    np.testing.assert_allclose(free, 1e6 - 2 * 2e9 * np.log(1 + 1.0 * t), rtol=1e-6)
    assert CAVITATION_PRESSURE == pytest.approx(2.34e3 - 101.325e3)  # water's vapour pressure at 20 C, gauge


def test_a_kernel_too_small_for_the_particles_is_refused(contact):
    x, r = lattice_block(10, 10, radius=2e-3)
    with pytest.raises(ValueError, match=r"^fluid.smoothing_length: h = 1.400e-3 m leaves a typical particle 0 kernel neighbours"):
        sd.Simulation.from_particles(x, r, density=DENSITY, contact=contact, fluid=sd.SEAWATER)


def test_a_fast_draining_rock_is_integrated_in_sub_steps_and_one_too_fast_is_refused_before_any_step(contact):
    x, r = lattice_block(20, 11, radius=R)
    make = lambda k: sd.Simulation.from_particles(x, r, density=DENSITY, contact=contact,  # noqa: E731
                                                  fluid=sd.PoreFluid(permeability=k))
    slow = make(sd.SEAWATER.permeability)
    assert slow.diffusion_substeps == 1
    # Each step at most half the explicit limit: the steps needed grow in proportion to k.
    fast = make(1e-11)
    assert fast.diffusion_substeps > 1
    assert make(2e-11).diffusion_substeps in (2 * fast.diffusion_substeps - 1, 2 * fast.diffusion_substeps)
    fast.step(20)
    assert np.all(np.isfinite(fast.pore_pressure))
    # D = M k / mu = 2e3 m^2/s: the pressure would drain across a grain many times a step.
    with pytest.raises(ValueError, match=r"^fluid.permeability: k = 1.000e-9 m\^2 gives a pressure diffusivity D = M k / mu = "
                                         r"2.000e3 m\^2/s, which would take \d+ diffusion sub-steps .* run the case dry"):
        make(1e-9)


def test_a_case_takes_the_rocks_permeability_in_m2_or_darcies():
    from smsdem.case import Case

    assert Case(scale=0.1).fluid() == sd.SEAWATER
    fluid = Case(scale=0.1, permeability="1mD").fluid()
    assert fluid.permeability == pytest.approx(9.869233e-16) and fluid.biot_modulus == sd.SEAWATER.biot_modulus
    assert Case(scale=0.1, permeability=1e-13).fluid().diffusivity == pytest.approx(0.2)
    assert Case(scale=0.1, dry=True).fluid() is None
    with pytest.raises(ValueError, match=r"^permeability: a dry case has no pore fluid"):
        Case(scale=0.1, dry=True, permeability=1e-15)
    with pytest.raises(ValueError, match=r"^permeability: unknown unit 'mm' for a quantity in m\^2"):
        Case(scale=0.1, permeability="1mm")
    # More than any rock's, 100 m^2 for 100 mD: refused as the case is made, with the unit meant.
    with pytest.raises(ValueError, match=r'^permeability: 100 m\^2 is more than any rock.s permeability .*100 mD is '
                                         r'9.87e-14 m\^2, or give it as text: "100mD"'):
        Case(scale=0.1, permeability=100)
    # Too fast a drainage for the time step is found once the block is packed; named as the case names it.
    with pytest.raises(ValueError, match=r"^permeability: k = 1.000e-8 m\^2 .* more than the 1000 allowed"):
        Case(scale=0.05, permeability=1e-8, backend="cpu").run(progress=False)


def test_a_case_drains_its_cracks_when_asked_and_names_its_folder_so():
    from smsdem.case import Case
    from smsdem.sweeps import case_name

    assert not Case(scale=0.1).fluid().crack_drainage
    drained = Case(scale=0.1, permeability=1e-13, crack_drainage=True)
    assert drained.fluid() == sd.PoreFluid(permeability=1e-13, crack_drainage=True)
    assert case_name(drained).endswith("-k1e-13-cracks-drained")
    with pytest.raises(ValueError, match=r"^crack_drainage: a dry case has no pore fluid"):
        Case(scale=0.1, dry=True, crack_drainage=True)


def test_the_cracks_a_cut_opens_to_the_sea_are_held_at_its_pressure(backend):
    import dataclasses

    block = sd.Specimen.rectangle(0.024, 0.01, sd.BLACK, seed=3)
    fluid = dataclasses.replace(sd.SEAWATER, crack_drainage=True)
    sim = sd.Simulation(block, sd.Cutter.wedge(depth=0.002), fluid=fluid, ambient_pressure=20e6, backend=backend)
    result = sim.run(distance=0.002)
    drained = sim.drained
    assert 0 < drained.sum() == result.summary()["drained_grains"]
    assert result.summary()["case"]["fluid"]["crack_drainage"]
    # Each is a grain of a broken bond, held as the free surface is, at the sea's pressure exactly.
    assert np.isin(np.flatnonzero(drained), np.concatenate([result.cracks["i"], result.cracks["j"]])).all()
    assert sim.boundary[drained].all() and (sim.pore_pressure[drained] == 20e6).all()


def _shaken_wet_block(interval: int, fixed=None):
    """A bonded BLACK lattice at 30 MPa, its grains given random velocities up to 0.1 m/s."""
    x, r = lattice_block(20, 15, radius=R)
    v = 0.2 * (np.random.default_rng(3).random((len(x), 2)) - 0.5)
    rock = sd.BLACK
    return sd.Simulation.from_particles(x, r, density=DENSITY, contact=rock.contact, bond=rock.bond, bond_gap=1e-6,
                                        velocities=v, fixed=fixed, ambient_pressure=30e6, threads=1,
                                        fluid=sd.PoreFluid(permeability=1e-15, cavitation=False, interval=interval))


def test_a_shaken_wet_block_calms_when_the_fluid_is_coupled_every_step():
    # The coupling force is a stiffness as large as the contacts', applied a step late: the water
    # must store or drain the energy of the shake, not feed the grains more (held 3 steps, it does
    # 3,000 times the shake's energy of work on them by 6,000 steps).
    sim = _shaken_wet_block(1)
    shake = sim.energy["kinetic"]
    sim.step(6000)
    assert sim.energy["fluid_work"] < 0.01 * shake
    assert sim.energy["kinetic"] < shake
    assert np.abs(sim.pore_pressure - 30e6).max() < 1e5


def test_a_fluid_sub_cycled_on_moving_particles_is_warned_of():
    # Held for 3 steps, the same coupling sets the block moving at several m/s within 6,000 steps.
    with pytest.warns(RuntimeWarning, match=r"^fluid.interval: 3 DEM steps a fluid update hold its coupling force"):
        _shaken_wet_block(3)
    import warnings
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        _shaken_wet_block(3, fixed=np.ones(len(lattice_block(20, 15)[0]), bool))  # nothing moves: consolidation
