"""Bad input is refused with a ValueError naming the parameter before any step; a diverging run
stops with the step and particle and keeps what it recorded."""

import dataclasses
import re
import warnings

import numpy as np
import pytest

import smsdem as sd
from conftest import DENSITY, R, lattice_block


def build(contact, **kw):
    x, r = lattice_block(4, 4)
    args = dict(positions=x, radii=r, density=DENSITY, contact=contact)
    args.update(kw)
    return sd.Simulation.from_particles(args.pop("positions"), args.pop("radii"), **args)


@pytest.mark.parametrize(
    "change, name",
    [
        (lambda x, r: {"radii": np.where(np.arange(len(r)) == 3, -R, r)}, "radii"),
        (lambda x, r: {"radii": np.where(np.arange(len(r)) == 3, np.nan, r)}, "radii"),
        (lambda x, r: {"positions": np.where(np.arange(len(r))[:, None] == 2, np.nan, x)}, "positions"),
        (lambda x, r: {"positions": x[:, :1]}, "positions"),
        # Two disks on one centre have no contact normal: each would pass through the other unseen.
        (lambda x, r: {"positions": np.where(np.arange(len(r))[:, None] == 5, x[2], x)}, "positions: particles 2 and 5 share"),
        (lambda x, r: {"radii": r[:-1]}, "radii"),
        (lambda x, r: {"density": 0.0}, "density"),
        (lambda x, r: {"density": -2650.0}, "density"),
        (lambda x, r: {"dt": 1.0}, "dt"),
        # A step a million times under the critical one: a run of steps past counting (a record
        # interval overflowed u64).
        (lambda x, r: {"dt": 1e-14}, "dt: 1.0000e-14 s is under 1e-4 of the critical time step"),
        (lambda x, r: {"damping": 1.0}, "damping"),
        (lambda x, r: {"velocities": np.full((len(r), 2), np.inf)}, "velocities"),
        (lambda x, r: {"fixed": [True]}, "fixed"),
        # numpy makes True of any non-empty string: "no" would hold every particle.
        (lambda x, r: {"fixed": ["no"] * len(r)}, "fixed: expected 16 true/false flags"),
        (lambda x, r: {"soft": np.full(len(r), 0.5)}, "soft: expected 16 true/false flags"),
        (lambda x, r: {"porosity": 0.2}, "porosity: 0.2 sets the pore fluid's volumes"),
        # A soft bond of no strength is no bond: (0, 1], as documented.
        (lambda x, r: {"soft_factor": 0.0}, "soft_factor: must be in \\(0, 1\\] \\(-\\), got 0"),
        # 1.4 m for the paper's 1.4 mm: refused before the kernel lists are built of every pair.
        (lambda x, r: {"fluid": sd.PoreFluid(smoothing_length=1.4), "ambient_pressure": 1e6},
         "fluid.smoothing_length: h = 1.400e0 m is 1400 mean particle radii, at most 20"),
        (lambda x, r: {"threads": 0}, "threads"),
        # Water pressure acts through the pore fluid: none on a dry rock, and a gauge pressure >= 0.
        (lambda x, r: {"ambient_pressure": 20e6}, "ambient_pressure"),
        (lambda x, r: {"ambient_pressure": -1e6, "fluid": sd.SEAWATER}, "ambient_pressure"),
    ],
)
def test_bad_particle_input_names_the_parameter(contact, change, name):
    x, r = lattice_block(4, 4)
    with pytest.raises(ValueError, match=rf"^{name}\b"):
        build(contact, **change(x, r))


def test_the_smallest_time_step_a_refusal_advises_is_taken(contact):
    with pytest.raises(ValueError) as refused:
        build(contact, dt=1e-14)
    least = float(re.search(r"give at least (\S+) s$", str(refused.value)).group(1))
    assert build(contact, dt=least).dt == least
    assert least == pytest.approx(1e-4 * build(contact).critical_dt, rel=1e-15)


def test_bond_pairs_past_the_particle_count_are_refused(contact, bond):
    with pytest.raises(ValueError, match=r"^bond_pairs: pair 1 = \(3, 16\) points past the 16 particles"):
        build(contact, bond=bond, bond_pairs=[[0, 1], [3, 16]])
    with pytest.raises(ValueError, match=r"^bond_pairs"):
        build(contact, bond=bond, bond_pairs=[[0, -1]])
    with pytest.raises(ValueError, match=r"^bond_pairs"):
        build(contact, bond=bond, bond_pairs=[[2, 2]])
    with pytest.raises(ValueError, match=r"^bond:"):
        build(contact, bond_pairs=[[0, 1]])
    with pytest.raises(ValueError, match=r"^bond_pairs, bond_gap"):
        build(contact, bond=bond, bond_pairs=[[0, 1]], bond_gap=0.0)


@pytest.mark.parametrize(
    "make, name",
    [
        (lambda: sd.LinearContact(modulus=-1.0), "contact.modulus"),
        (lambda: sd.LinearContact(modulus=3.5), "contact.modulus"),
        (lambda: sd.LinearContact(modulus=1e9, friction=np.nan), "contact.friction"),
        (lambda: sd.LinearContact(modulus=1e9, stiffness_ratio=0), "contact.stiffness_ratio"),
        (lambda: sd.ParallelBond(modulus=34e9, tensile_strength=13.4, cohesion=9.8e6), "bond.tensile_strength"),
        (lambda: sd.ParallelBond(modulus=34e9, tensile_strength=13.4e6, cohesion=-1), "bond.cohesion"),
        (lambda: sd.ParallelBond(modulus=34e9, tensile_strength=1e6, cohesion=1e6, friction_angle=90), "bond.friction_angle"),
        (lambda: sd.ParallelBond(modulus=34e9, tensile_strength=1e6, cohesion=1e6, moment_factor=2.0), "bond.moment_factor"),
    ],
)
def test_bad_laws_are_refused_when_built(make, name):
    with pytest.raises(ValueError, match=rf"^{name}"):
        make()


def test_a_bond_friction_angle_in_radians_by_mistake_warns():
    # PFC's pb_fa is in degrees too, but a script's math.radians(30) was taken as half a degree.
    with pytest.warns(RuntimeWarning, match=r"^bond\.friction_angle: 0\.523599 degrees, which as radians would be 30 "
                                            r"degrees: the angle is taken in degrees$"):
        sd.ParallelBond(modulus=34e9, tensile_strength=1e6, cohesion=1e6, friction_angle=np.radians(30))
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        for angle in (0.0, 20.8):
            sd.ParallelBond(modulus=34e9, tensile_strength=1e6, cohesion=1e6, friction_angle=angle)


def test_a_modulus_in_gpa_by_mistake_gets_a_hint():
    with pytest.raises(ValueError, match=r"SI units \(3\.5 GPa is 3\.5e9"):
        sd.LinearContact(modulus=3.5)


@pytest.mark.parametrize("make, message", [
    (lambda c: build(c, density=3.05), r"^density: 3\.05 kg/m\^3 is no rock's density .*3\.05 g/cm\^3 is 3050"),
    (lambda c: build(c, density=True), r"^density: expected a number"),
    (lambda c: build(c, threads=10**6), r"^threads: 1000000 is more than 1024"),
    # A skin in mm given as m lists every pair of a block (24,000 grains: 3e8 pairs, out of memory).
    (lambda c: build(c, skin=0.25), r"^skin: 2\.5e-1 m is more than the largest grain's diameter, 2e-3 m"),
    (lambda c: build(c, bond=sd.PAPER_BLACK.bond, bond_gap=0.3),
     r"^bond_gap: 0\.3 m is more than the largest grain's diameter \(0\.002 m\); smsdem takes SI units"),
    (lambda c: build(c, positions=np.zeros((0, 2)), radii=np.zeros(0), bond=sd.PAPER_BLACK.bond, bond_gap=0.0),
     r"^positions: at least one particle is needed"),
    (lambda c: sd.PoreFluid(boundary=["count"]), r"^fluid\.boundary: "),
    (lambda c: sd.PoreFluid(interval=2.0), r"^fluid\.interval: a whole number >= 1 of DEM steps, got 2\.0"),
    (lambda c: sd.Specimen.rectangle(0.01, 0.01, "black", seed=[1, 2]), r"^seed: a whole number >= 0"),
    (lambda c: sd.Specimen.rectangle(0.01, 0.01, "black", stages=0), r"^stages: a whole number >= 1"),
    (lambda c: dataclasses.replace(sd.BLACK, r_min=0.5, r_max=0.75),
     r"^r_min: 0\.5 m is no grain's radius \(at most 0\.1 m taken\); smsdem takes SI units \(0\.5 mm is 0\.0005 m\)$"),
    (lambda c: sd.Cutter.wedge(depth=2.25), r"^cutter\.depth: 2\.25 m is no cutting depth .*\(2\.25 mm is 0\.00225 m\)$"),
    # A review's rock file: 0.3 for 0.3 mm bonded every grain to every other (29,403 bonds for 243).
    (lambda c: dataclasses.replace(sd.BLACK, bond_gap=0.3, macro={}),
     r"^bond_gap: 0\.3 m is more than the largest grain's diameter \(0\.0015 m\); smsdem takes SI units \(0\.3 mm is "
     r"0\.0003 m\)$"),
])
def test_input_found_by_the_constructor_properties_is_refused_naming_it(contact, make, message):
    """Each of these once ran (a bool as 1 kg/m^3), hung (a million threads) or raised the wrong error."""
    with pytest.raises(ValueError, match=message):
        make(contact)


@pytest.mark.parametrize("make, message", [
    (lambda c: build(sd.BLACK), r"^contact: expected a smsdem\.LinearContact, got Rock$"),
    (lambda c: build(c, bond=sd.BLACK.contact), r"^bond: expected a smsdem\.ParallelBond or None, got LinearContact$"),
    (lambda c: build(c, fluid="seawater"), r"^fluid: expected a smsdem\.PoreFluid or None, got str$"),
    (lambda c: sd.Simulation(sd.BLACK, sd.Cutter.wedge()), r"^specimen: expected a smsdem\.Specimen, got Rock$"),
    (lambda c: sd.Simulation(sd.Specimen.rectangle(0.012, 0.006, "black", seed=1), "wedge"),
     r"^cutter: expected a smsdem\.Cutter, got str$"),
])
def test_an_object_of_the_wrong_kind_is_refused_naming_what_was_expected(contact, make, message):
    with pytest.raises(ValueError, match=message):
        make(contact)


def test_a_cut_record_longer_than_the_cut_is_refused():
    block = sd.Specimen.rectangle(0.012, 0.006, "black", seed=1)
    with pytest.raises(ValueError, match=r"^record_spacing: 10 m is longer than the longest cut of this block"):
        sd.Simulation(block, sd.Cutter.wedge(depth=0.001), record_spacing=10.0)


def test_divergence_names_step_and_particle_and_keeps_records(contact, bond):
    x, r = lattice_block(10, 6)
    sim = sd.Simulation.from_particles(
        x, r, density=DENSITY, contact=contact, bond=bond, bond_gap=1e-9, fixed=x[:, 1] < R
    )
    top = x[:, 1].max()
    sim.add_wall([[-1e-3, top - 3e-3], [-1e-3, top + 5e-3], [-10e-3, top + 5e-3]], velocity=(2.0, 0.0))
    sim.step(3000)
    cracks_before, history_before = sim.cracks, sim.walls[0].history
    assert len(cracks_before) > 0
    v = sim.velocities.copy()
    v[7] = [1e7, 0.0]
    sim.set_velocities(v)
    with pytest.raises(sd.DivergenceError, match="step 3000.*particle 7") as err:
        sim.step(10)
    assert (err.value.step, err.value.particle) == (3000, 7)
    assert err.value.time == pytest.approx(3000 * sim.dt)
    assert len(sim.cracks) >= len(cracks_before)
    assert len(sim.walls[0].history) == len(history_before) + 1


def test_a_bond_law_without_bonds_asked_for_is_refused(contact, bond):
    with pytest.raises(ValueError, match=r"^bond: a ParallelBond was given but no bonds asked for"):
        build(contact, bond=bond)


def test_a_panic_in_the_core_is_a_python_exception_not_an_abort():
    # In a subprocess: were the core built to abort on panic, the interpreter itself would die.
    import subprocess
    import sys

    script = ("from smsdem import _core\n"
              "try:\n    _core._panic('core invariant broken')\n"
              "except BaseException as e:\n    print(type(e).__name__, e)\n"
              "print('interpreter alive')\n")
    out = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, timeout=60)
    assert out.returncode == 0, out.stderr
    assert "PanicException core invariant broken" in out.stdout and "interpreter alive" in out.stdout


@pytest.mark.parametrize("make, name", [
    (lambda v: sd.Case(dry=v), "dry"),
    (lambda v: sd.PoreFluid(cavitation=v), "fluid.cavitation"),
    (lambda v: sd.PoreFluid(boundary_force=v), "fluid.boundary_force"),
])
@pytest.mark.parametrize("value", ["false", "no", "0", 1, 0, None])
def test_a_flag_is_a_bool_not_anything_truthy(make, name, value):
    # bool("false") is True: a word or a number taken for a flag would silently flip it.
    with pytest.raises(ValueError, match=rf"^{name}: true or false, got {value!r}"):
        make(value)


def test_a_cut_run_needs_a_distance_or_a_duration_and_not_both():
    sim = sd.Simulation(sd.Specimen.rectangle(0.012, 0.006, "black", seed=1), sd.Cutter.wedge(depth=0.001))
    with pytest.raises(ValueError, match=r"^run: give distance \(m\) or duration \(s\): how far or how long to cut$"):
        sim.run(progress=False)
    with pytest.raises(ValueError, match=r"^run: .*not both"):
        sim.run(1e-3, distance=1e-3)


def test_a_missing_checkpoint_is_said_to_be_missing_not_damaged(tmp_path):
    missing = tmp_path / "missing.npz"
    with pytest.raises(FileNotFoundError, match=rf"^{missing}: no such file$"):
        sd.Simulation.load_checkpoint(missing)


def test_a_case_of_an_unknown_rock_names_the_presets_and_rock_files():
    with pytest.raises(ValueError, match=r"^rock: one of black, paper-black, paper-white, white, a rock file \(\.json or "
                                         r"\.toml, as smsdem calibrate writes\) or a smsdem\.Rock, got 'granite'$"):
        sd.Case(rock="granite")
    with pytest.raises(ValueError, match=r"^rock: no rock file granite\.toml$"):
        sd.Case(rock="granite.toml")
    with pytest.raises(ValueError, match=r"got 'Black' \(did you mean 'black'\? the names are lower case\)$"):
        sd.Case(rock="Black")


@pytest.mark.parametrize("make, message", [
    (lambda: sd.Case(depth=3), r"^depth: 3 m is no cutting depth \(at most 0\.1 m taken\); smsdem takes SI units "
                               r"\(3 mm is 0\.003 m\)$"),
    (lambda: sd.Case(scale=0.2, distance=20), r"^distance: cutting 20\.0 m would bring the tool .* at most about 0\.05325 m; "
                                              r"smsdem takes SI units \(20 mm is 0\.02 m\)$"),
])
def test_a_case_s_length_in_mm_given_as_m_is_said_to_be(make, message):
    with pytest.raises(ValueError, match=message):
        make()


@pytest.mark.parametrize("make, message", [
    (lambda: sd.Case(scale=0), r"^scale: must be in \(0, 1\] \(-\), got 0\.0$"),
    (lambda: sd.Case(scale=20), r"^scale: must be in \(0, 1\] \(-\), got 20\.0$"),
    (lambda: sd.Cutter(tip_angle=0), r"^cutter\.tip_angle: must be in \(0, 180\) \(degrees\), got 0\.0$"),
])
def test_a_range_open_at_zero_says_so(make, message):
    with pytest.raises(ValueError, match=message):
        make()


@pytest.mark.parametrize("make, message", [
    (lambda c: sd.Case(pressure=20), r"^pressure: 20 Pa is implausibly small for a water pressure; .*20 MPa is 20e6"),
    (lambda c: sd.Case(pressure="20"), r"^pressure: 20 Pa is implausibly small"),
    # No sea is deeper than 110 MPa: a water pressure past 200 MPa is a slip of the keys.
    (lambda c: sd.Case(pressure="300MPa"), r"^pressure: 3e\+08 Pa \(300 MPa\) is more than any sea's"),
    (lambda c: build(c, fluid=sd.SEAWATER, ambient_pressure=2e13), r"^ambient_pressure: 2e\+13 Pa \(2e\+07 MPa\) is more"),
    (lambda c: build(c, fluid=sd.SEAWATER, ambient_pressure=20), r"^ambient_pressure: 20 Pa is implausibly small"),
    (lambda c: sd.lab.biaxial(sd.BLACK, (2, 5)), r"^confining: 2 Pa is implausibly small for a confining stress"),
    (lambda c: sd.lab.brazilian(sd.BLACK, platen_speed=25), r"^platen_speed: 25 m/s is faster than a quasi-static test"),
    (lambda c: sd.lab.uniaxial_compression(sd.BLACK, platen_speed=2.0), r"^platen_speed: 2 m/s is faster"),
    (lambda c: sd.lab.biaxial(sd.BLACK, platen_speed=50), r"^platen_speed: 50 m/s .*50 mm/s is 0\.05 m/s"),
    # A strength is typed in MPa, not GPa: that hint alone.
    (lambda c: sd.ParallelBond(modulus=1e9, tensile_strength=110, cohesion=1e6),
     r"^bond.tensile_strength: 110 Pa is implausibly small for rock; smsdem takes SI units \(110 MPa is 110e6\)$"),
    (lambda c: sd.calibrate.Targets(ucs_pa=34e6, tensile_strength_pa=4e6, young_modulus_pa=9.8),
     r"^young_modulus_pa: 9.8 Pa is implausibly small .*\(9.8 GPa is 9.8e9, 9.8 MPa is 9.8e6\)$"),
])
def test_a_pressure_or_platen_speed_typed_in_other_units_is_refused_with_a_hint(contact, make, message):
    # 20 for 20 MPa ran at 20 Pa, and 25 for 25 mm/s closed the platens at 25 m/s.
    with pytest.raises(ValueError, match=message):
        make(contact)


def test_a_run_s_flags_are_bools_checked_before_the_packing(monkeypatch):
    import smsdem.case as case_module

    monkeypatch.setattr(case_module.Case, "specimen", lambda self: pytest.fail("packed before the flags were checked"))
    for flag in ("progress", "resume", "overwrite"):
        with pytest.raises(ValueError, match=rf"^{flag}: true or false, got 'yes'"):
            sd.Case(scale=0.1).run(**{flag: "yes"})


def test_zero_and_a_kilopascal_to_200_mpa_are_taken():
    assert sd.Case(pressure=0).pressure == 0.0 and sd.Case(pressure="1kPa").pressure == 1e3 and sd.Case(pressure="200MPa").pressure == 200e6


def test_quantities_typed_as_text_are_taken_with_their_units_and_kept_as_numbers():
    from smsdem.calibrate import Targets

    targets = Targets(ucs_pa="33.73MPa", tensile_strength_pa="3.84e6", young_modulus_pa="9.85 GPa",
                      friction_angle_deg="32.19")
    assert dataclasses.astuple(targets) == (33.73e6, 3.84e6, 9.85e9, None, 32.19)
    rock = dataclasses.replace(sd.BLACK, r_min="0.5mm", r_max="0.75 mm", density="3050", soft_fraction="0.4", macro={})
    assert (rock.r_min, rock.r_max, rock.density, rock.soft_fraction) == (0.5e-3, 0.75e-3, 3050.0, 0.4)
    case = sd.Case(scale=0.2, depth="2mm", tip_angle="50", inclination="40", tool_friction="0.3")
    assert (case.depth, case.tip_angle, case.inclination, case.tool_friction) == (2e-3, 50.0, 40.0, 0.3)
    assert sd.LinearContact(modulus="3.5GPa").modulus == 3.5e9
    assert sd.Cutter.wedge(depth="3mm", speed="1m/s").depth == 3e-3
    # A viscosity as people write it; a megapascal-second is refused as a milli mistyped.
    assert [sd.PoreFluid(viscosity=v).viscosity for v in ("1mPa s", "1 mPa.s", "1cP", "0.001 Pa s")] == [1e-3] * 4
    with pytest.raises(ValueError, match=r"^fluid\.viscosity: unknown unit 'MPa s' .* did you mean 'mPa s'"):
        sd.PoreFluid(viscosity="1MPa s")
    # Where units has no suffixes for the unit, a bare number only; a milli for a mega is refused.
    assert sd.Cutter.wedge(tip_angle="60deg", inclination="0.7854rad").inclination == pytest.approx(45.0, abs=1e-3)
    with pytest.raises(ValueError, match=r"^cutter\.tip_angle: unknown unit 'mm' for a quantity in degrees"):
        sd.Cutter.wedge(tip_angle="60mm")
    assert [dataclasses.replace(sd.BLACK, density=v, macro={}).density for v in ("3050kg/m^3", "3.05 g/cm3")] == [3050.0] * 2
    with pytest.raises(ValueError, match=r"^density: unknown unit 'kg' for a quantity in kg/m\^3"):
        dataclasses.replace(sd.BLACK, density="3050 kg")
    with pytest.raises(ValueError, match=r"^contact\.modulus: unknown unit 'mPa' .* did you mean 'MPa'\?"):
        sd.LinearContact(modulus="20mPa")
    with pytest.raises(ValueError, match=r"^r_min: expected a number in m or one with a unit"):
        dataclasses.replace(sd.BLACK, r_min="half a millimetre")


def test_a_case_keeps_python_ints_and_the_lab_values_confining_stresses_are_checked_before_packing(monkeypatch):
    import json

    case = sd.Case(seed=np.int64(3), threads=np.int64(2))
    assert type(case.seed) is int and type(case.threads) is int
    json.dumps(case.__dict__)  # case.json holds it
    from smsdem.calibrate import lab_values

    monkeypatch.setattr("smsdem.specimen.Specimen.pack", lambda *a, **k: pytest.fail("a specimen was packed"))
    with pytest.raises(ValueError, match=r"^confining: 2 Pa is implausibly small for a confining stress"):
        lab_values(sd.BLACK, confining=("2MPa", "2"))


def test_a_rock_copied_with_other_micro_parameters_drops_the_lab_values_it_was_not_measured_with():
    import pickle

    from smsdem import theory

    renamed = dataclasses.replace(sd.BLACK, name="my black")
    assert renamed.macro == sd.BLACK.macro
    with pytest.warns(UserWarning, match=r"rock 'black': its lab values \(macro\) were measured with another bond_gap"):
        wider = dataclasses.replace(sd.BLACK, bond_gap=5e-4)
    assert wider.macro == {} and theory.for_cut(wider.macro, 3e-3, 15.0, 0.5) is None
    # Its own values, given with the change, are kept.
    own = dataclasses.replace(sd.BLACK, bond_gap=5e-4, macro={"ucs_pa": 30e6})
    assert dataclasses.replace(own, name="mine").macro == {"ucs_pa": 30e6}
    # Through a pickle (a spawned worker's rock) the values still know what they were measured with.
    sent = pickle.loads(pickle.dumps(sd.BLACK))
    assert sent.macro == sd.BLACK.macro
    with pytest.warns(UserWarning, match="measured with another bond_gap"):
        assert dataclasses.replace(sent, bond_gap=5e-4).macro == {}
    # None means no lab values; anything but a mapping is refused by name.
    assert dataclasses.replace(sd.BLACK, macro=None).macro == {}
    with pytest.raises(TypeError, match=r"^macro: a dict of lab values \(keys such as ucs_pa\), got float"):
        dataclasses.replace(sd.BLACK, macro=34e6)


def test_one_confining_stress_is_taken_as_one_not_as_the_characters_of_its_text(monkeypatch):
    from smsdem import lab, lab_biaxial

    # Not the loading under test: each test's "curve" peaks at three times its confining stress.
    monkeypatch.setattr(lab_biaxial, "_biaxial_one", lambda spec, s, *a: lab.BiaxialCurve(*[np.zeros(2)] * 7)._replace(
        axial_stress=np.array([0.0, 3 * s])))
    spec = sd.Specimen.rectangle(0.006, 0.006, sd.BLACK, seed=1)  # packed once, for all of them
    monkeypatch.setattr(lab_biaxial, "specimen_for", lambda *a: spec)
    assert lab.biaxial(sd.BLACK, confining="2MPa").confining_pa == [2e6]
    assert lab.biaxial(sd.BLACK, confining=5e6).peak_stress_pa == [15e6]
    with pytest.raises(ValueError, match=r"^confining: 2 Pa is implausibly small for a confining stress"):
        lab.biaxial(sd.BLACK, confining=2)
    assert lab.biaxial(sd.BLACK, confining=(s * 1e6 for s in (2, 5))).confining_pa == [2e6, 5e6]
    assert lab.biaxial(sd.BLACK, confining=np.array(8e6)).confining_pa == [8e6]
    from smsdem.calibrate import Targets, calibrate

    with pytest.raises(ValueError, match=r"^confining: a cohesion or friction-angle target needs biaxial tests at two or "
                                         r"more different confining stresses \(Pa\), got \[2000000.0\]"):
        calibrate(sd.BLACK, Targets(33e6, 3.8e6, 9.8e9, friction_angle_deg=30.0), confining="2MPa")
