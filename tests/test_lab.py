"""Lab tests: the paper's Eq. 1-2, the Mohr-Coulomb fit, and the virtual uniaxial compression test."""

import dataclasses
import json
import math
import re
import subprocess
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import pytest

import smsdem as sd
from conftest import assert_plain
from smsdem import gauges, jaws, lab, lab_biaxial, lab_loading, strength


def test_lab_data_formulas():
    assert strength.compressive_strength(1.0e5, 1.0e-3) == pytest.approx(1.0e8)
    # A 25 mm disk failing under 2 kN per metre: 2 F / (pi D) = 50.9 kPa.
    assert strength.brazilian_tensile_strength(2.0e3, 0.025) == pytest.approx(2 * 2.0e3 / (math.pi * 0.025))
    with pytest.raises(ValueError, match="^area"):
        strength.compressive_strength(1.0, 0.0)


def test_mohr_coulomb_fit_recovers_the_papers_black_sample():
    # Table 2 obeys Mohr-Coulomb exactly (physics.md): c = 9.31 MPa, phi = 32.19 deg give UCS 33.73 MPa.
    c, phi = 9.31e6, math.radians(32.19)
    ucs = 2 * c * math.cos(phi) / (1 - math.sin(phi))
    q = (1 + math.sin(phi)) / (1 - math.sin(phi))
    sigma3 = np.array([2e6, 5e6, 8e6, 10e6])
    fit = strength.mohr_coulomb_fit(sigma3, ucs + q * sigma3)
    assert fit.cohesion_pa == pytest.approx(c, rel=1e-9)
    assert fit.friction_angle_deg == pytest.approx(32.19, rel=1e-9)
    assert fit.ucs_pa == pytest.approx(33.73e6, rel=1e-3)
    assert_plain(dataclasses.asdict(fit), "fit")  # polyfit's numpy floats, whose repr is np.float64(...)
    # Both samples' Table 2 cohesions are the line of slope phi through their UCS, to four digits.
    assert strength.mohr_coulomb_cohesion(33.73e6, 32.19) == pytest.approx(9.31e6, rel=5e-4)
    assert strength.mohr_coulomb_cohesion(20.57e6, 29.67) == pytest.approx(5.98e6, rel=5e-4)
    with pytest.raises(ValueError, match="^sigma3, sigma1"):
        strength.mohr_coulomb_fit([2e6], [40e6])
    with pytest.raises(ValueError, match="^sigma1: the peaks rise"):
        strength.mohr_coulomb_fit([2e6, 5e6], [40e6, 41e6])


@pytest.fixture(scope="module")
def compression():
    return lab.uniaxial_compression(sd.PAPER_BLACK, width=0.0125, height=0.025, seed=1)


def test_uniaxial_compression_rises_peaks_and_fails(compression):
    r = compression
    k = int(np.argmax(r.axial_stress))
    assert r.ucs_pa == r.axial_stress[k] > 0
    assert r.axial_stress[-1] < 0.7 * r.ucs_pa, "the test runs past the peak until the stress has fallen"
    assert (np.diff(r.axial_strain) > 0).all()
    # Secant modulus and Poisson's ratio at half the peak.
    half = int(np.argmax(r.axial_stress >= 0.5 * r.ucs_pa))
    assert r.young_modulus_pa == pytest.approx(r.axial_stress[half] / r.axial_strain[half])
    assert 0.0 < r.poisson_ratio < 0.5
    # The platens' closure holds the compliance of their contacts and of the specimen's ends besides
    # the rock's, in series: the gauge bands inside shorten less, so the rock itself is stiffer.
    rising = slice(1, k + 1)
    assert (0 < r.gauge_strain[rising]).all() and (r.gauge_strain[rising] < r.axial_strain[rising]).all()
    assert r.young_modulus_gauge_pa == pytest.approx(r.axial_stress[half] / r.gauge_strain[half])
    assert r.young_modulus_gauge_pa > r.young_modulus_pa
    assert r.cracks_tensile[-1] + r.cracks_shear[-1] > r.cracks_tensile[k] + r.cracks_shear[k] >= 0
    s = r.summary()
    assert {"ucs_pa", "young_modulus_pa", "poisson_ratio", "young_modulus_gauge_pa", "poisson_ratio_gauge", "cracks_tensile",
            "cracks_shear"} <= set(s)
    assert_plain(s)


def test_a_biaxial_summary_holds_python_numbers(monkeypatch):
    # Not the loading under test: each test's "curve" peaks at 3 MPa plus four times its confinement,
    # the envelope's values numpy's polyfit gives.
    monkeypatch.setattr(lab_biaxial, "_biaxial_one", lambda spec, s, *a: lab.BiaxialCurve(*[np.zeros(2)] * 7)._replace(
        axial_stress=np.array([0.0, 3e6 + 4 * s])))
    spec = sd.Specimen.rectangle(0.006, 0.006, sd.BLACK, seed=1)
    s = lab.biaxial(sd.BLACK, (2e6, 5e6), specimen=spec).summary()
    assert_plain(s)
    assert s["friction_angle_deg"] == pytest.approx(math.degrees(math.asin(3 / 5))) and s["envelope_ucs_pa"] == pytest.approx(3e6)


def test_the_lateral_strain_is_the_bands_widening_whatever_its_drift_rotation_or_one_grain_doing():
    rng = np.random.default_rng(4)
    x0 = rng.uniform([0.0, 0.0], [0.025, 0.025], (400, 2))  # m
    # 1e-4 widening, 3e-4 shortening, a rotation of 2e-3 rad and a drift of 5 um.
    gradient = np.array([[1e-4, -2e-3], [2e-3, -3e-4]])
    x = x0 + (x0 - x0.mean(axis=0)) @ gradient.T + [5e-6, -1e-6]
    inside = np.arange(len(x0))
    assert gauges.lateral_strain(x, x0, inside) == pytest.approx(1e-4, rel=1e-9)
    # One edge grain pushed out by 20 um: the width between the outermost grains (the reading
    # before the fit) makes the strain several times what it is; the fit moves by 11 %.
    edge = int(np.argmax(x0[:, 0]))
    x[edge, 0] += 20e-6
    assert gauges.lateral_strain(x, x0, inside) == pytest.approx(1e-4, rel=0.15)
    r = np.full(len(x0), 1e-4)
    assert gauges.width_at_mid_height(x, r, 0.0125, 1.0) / gauges.width_at_mid_height(x0, r, 0.0125, 1.0) - 1 > 5e-4
    # Too few particles, or all in one column: no strain is read, rather than a minimum-norm guess.
    assert np.isnan(gauges.lateral_strain(x, x0, inside[:2]))
    column = x0.copy()
    column[:, 0] = 0.01
    assert np.isnan(gauges.lateral_strain(column + 1e-6, column, inside))


def _assert_pngs(folder, *names):
    for name in names:
        assert (folder / f"{name}.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n", name


def test_the_folder_holds_the_specimen_as_the_test_left_it(compression, tmp_path):
    # For ParaView: the grains where they ended, each one's displacement, the bonds no crack broke,
    # and the cracks; a PFC user looks at the failed specimen, not at the packing.
    out = compression.save(tmp_path / "ucs")
    spec, end = compression.specimen, compression.positions_at_end
    positions, _, fields = sd.vtk.read_particles(out / "snapshots" / "particles_end.vtp")
    np.testing.assert_array_equal(positions, end)
    moved = fields["displacement_m"]
    np.testing.assert_array_equal(moved, end - spec.positions)
    top, bottom = spec.positions[:, 1] > 0.9 * 0.025, spec.positions[:, 1] < 0.1 * 0.025
    assert moved[top, 1].mean() < 0 < moved[bottom, 1].mean(), "the platens closed on the specimen"
    bonds = sd.vtk.read_polydata(out / "snapshots" / "bonds_end.vtp")["cell_data"]["bond"]
    broken = {(int(i), int(j)) for i, j in zip(compression.cracks["i"], compression.cracks["j"])}
    assert len(bonds) == len(spec.bond_pairs) - len(compression.cracks) > 0
    assert not broken & {tuple(map(int, spec.bond_pairs[k])) for k in bonds}
    cracks = sd.vtk.read_polydata(out / "snapshots" / "cracks_end.vtp")
    assert len(cracks["points"]) == len(compression.cracks)
    assert (out / "snapshots.pvd").is_file()
    # A result kept from before it had its end (a pickle of an older smsdem) saves the rest.
    older = dataclasses.replace(compression, positions_at_end=None).save(tmp_path / "older")
    assert (older / "summary.json").is_file() and not (older / "snapshots").exists()


def test_cli_writes_the_ucs_summary(tmp_path):
    subprocess.run(
        [sys.executable, "-m", "smsdem", "lab", "ucs", "--rock", "paper-black", "--out", str(tmp_path),
         "--width", "12.5mm", "--height", "25mm", "--seed", "1", "--quiet"],
        check=True, capture_output=True,
    )
    s = json.loads((tmp_path / "summary.json").read_text())
    assert s["ucs_pa"] > 0 and s["young_modulus_pa"] > 0 and 0 < s["poisson_ratio"] < 0.5
    # What it takes to run the test again: the rock, the specimen's size and its packing's seed.
    assert (s["rock"], s["width_m"], s["height_m"], s["seed"]) == (sd.PAPER_BLACK.name, pytest.approx(0.0125), pytest.approx(0.025), 1)
    # The whole rock as run, as a cut's summary holds it: a preset's name alone would not say what
    # a later version changed, nor a rock file's which file.
    assert sd.Rock.from_dict(s["rock_parameters"]) == sd.PAPER_BLACK and s["version"] == sd.__version__
    assert s["damping"] == 0.7 and 0 < s["locked_in_stress_pa"] < 1e-4 * sd.PAPER_BLACK.contact.modulus
    assert (tmp_path / "curve.csv").read_text().startswith("axial_strain,lateral_strain,axial_stress_pa")
    _assert_pngs(tmp_path / "figures", "curve", "cracks")
    # The crack log, one row a broken bond, as a cut's cracks.csv has it: the summary's counts.
    cracks = np.genfromtxt(tmp_path / "cracks.csv", delimiter=",", names=True, dtype=None, encoding="utf-8")
    assert cracks.dtype.names == ("time_s", "step", "x_m", "y_m", "mode", "i", "j", "nx", "ny")
    assert ((cracks["mode"] == "tensile").sum(), (cracks["mode"] == "shear").sum()) == (s["cracks_tensile"], s["cracks_shear"])


def _segment_distance(x: np.ndarray, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Distance from each point of `x` to the segment from `a` to `b`."""
    t = np.clip((x - a) @ (b - a) / ((b - a) @ (b - a)), 0.0, 1.0)
    return np.linalg.norm(x - (a + t[:, None] * (b - a)), axis=1)


def test_the_brazilian_jaws_are_isrm_arcs_touching_the_disk_only_at_its_poles():
    spec = sd.Specimen.disk(0.0125, sd.PAPER_BLACK, seed=1)
    x, r = spec.positions, spec.radii
    bottom_y, top_y = (x[:, 1] - r).min(), (x[:, 1] + r).max()
    centre_x, radius = 0.5 * ((x[:, 0] - r).min() + (x[:, 0] + r).max()), 0.5 * (top_y - bottom_y)
    for pole_y, facing in ((bottom_y, +1), (top_y, -1)):
        face_y = jaws.jaw_face(x, r, centre_x, pole_y, radius, 1.5, facing)
        assert facing * (pole_y - face_y) >= 0, "a jaw only backs off from the pole"
        jaw = jaws.jaw_outline(centre_x, face_y, radius, 1.5, facing)
        arc = jaw[: jaws.JAW_SEGMENTS + 1]
        # Its segments are tangent to the ISRM circle, the middle one at the pole.
        centre = np.array([centre_x, face_y + facing * 1.5 * radius])
        middles = 0.5 * (arc[1:] + arc[:-1])
        assert np.linalg.norm(middles - centre, axis=1) == pytest.approx(1.5 * radius, rel=1e-12)
        assert middles[jaws.JAW_SEGMENTS // 2] == pytest.approx([centre_x, face_y])
        # Every particle clears every segment of the jaw (its back included), and one just touches.
        clearance = np.min([_segment_distance(x, a, b) for a, b in zip(jaw, np.roll(jaw, -1, axis=0))], axis=0) - r
        assert clearance.min() == pytest.approx(0.0, abs=1e-12)
    with pytest.raises(ValueError, match="^jaw_ratio"):
        lab.brazilian(sd.PAPER_BLACK, diameter=0.0125, jaw_ratio=0.9)


def test_a_lab_test_refuses_a_specimen_of_another_rock_and_bad_record_counts_before_any_work(compression):
    black = compression.specimen
    for test in (lab.uniaxial_compression, lab.brazilian, lab.biaxial):
        with pytest.raises(ValueError, match=r"^specimen: packed and bonded as .black \(paper's Table 3\)., but the test is of 'white'"):
            test(sd.WHITE, specimen=black)
        with pytest.raises(ValueError, match="^records: a whole number >= 1"):
            test(sd.PAPER_BLACK, specimen=black, records=0)


def test_brazilian_disk_splits_at_its_peak_force(tmp_path):
    r = lab.brazilian(sd.PAPER_BLACK, diameter=0.0125, seed=1)
    assert r.tensile_strength_pa == pytest.approx(2 * r.force.max() / (math.pi * r.diameter))
    assert r.force[-1] < 0.7 * r.force.max() and r.cracks_tensile[-1] > 0
    # Split, not seated: past the peak (the jaws close at the platen speed from the start) bonds
    # break within a quarter of the diameter of the disk's centre, where a split begins.
    x, radii, c = r.specimen.positions, r.specimen.radii, r.cracks
    centre = 0.5 * (np.min(x - radii[:, None], axis=0) + np.max(x + radii[:, None], axis=0))
    after_peak = c["time"] > r.closure[np.argmax(r.force)] / r.platen_speed
    assert (after_peak & (np.hypot(c["x"] - centre[0], c["y"] - centre[1]) < 0.25 * r.diameter)).any() and r.failed
    assert 0.0122 < r.diameter < 0.0126
    assert_plain(r.summary())
    assert r == r and r != dataclasses.replace(r) and r.specimen != dataclasses.replace(r.specimen)  # identity, not arrays
    assert repr(r).startswith("BrazilianResult(tensile_strength_pa=") and len(repr(r)) < 200, "its numbers, not its curves"
    subprocess.run(
        [sys.executable, "-m", "smsdem", "lab", "brazilian", "--rock", "paper-black", "--out", str(tmp_path), "--diameter", "0.0125",
         "--seed", "1", "--threads", "2", "--quiet"],
        check=True, capture_output=True,
    )
    s = json.loads((tmp_path / "summary.json").read_text())
    assert s["tensile_strength_pa"] == pytest.approx(r.tensile_strength_pa) and s["porosity"] == r.specimen.porosity
    _assert_pngs(tmp_path / "figures", "curve", "cracks")
    assert len((tmp_path / "cracks.csv").read_text().splitlines()) == 1 + len(r.cracks)
    # The crack log the figure draws is the test's: its count is the curve's last.
    assert len(r.cracks) == r.cracks_tensile[-1] + r.cracks_shear[-1]
    # From Python, the folder the CLI wrote, its packing's seed included.
    mine = r.save(tmp_path / "py", figures=False, snapshots=False)
    for name in ("curve.csv", "cracks.csv"):
        assert (mine / name).read_text() == (tmp_path / name).read_text(), name
    assert (tmp_path / "snapshots.pvd").is_file() and not (mine / "snapshots.pvd").exists()
    # The specimen at the end, at the time the test stopped (its last crack at or before it), as
    # ParaView shows a cut's frames: the collection's timestep and each file's TimeValue.
    from smsdem import vtk

    assert r.time_at_end >= r.cracks["time"].max() > 0
    steps = re.findall(r'timestep="([^"]+)"', (tmp_path / "snapshots.pvd").read_text())
    assert len(steps) == 3 and {float(s) for s in steps} == {r.time_at_end}
    for kind in ("particles", "bonds", "cracks"):
        field = vtk.read_polydata(tmp_path / "snapshots" / f"{kind}_end.vtp")["field_data"]
        assert {k: a.tolist() for k, a in field.items()} == {"TimeValue": [r.time_at_end]}, kind
    assert not (mine / "snapshots").exists() and not (mine / "figures").exists()
    assert json.loads((mine / "summary.json").read_text()) == s and s["seed"] == 1
    with pytest.raises(ValueError, match=r"^out: .* holds an earlier run \(summary\.json\); give another folder or overwrite=True"):
        r.save(mine)
    assert (r.save(mine, overwrite=True) / "figures" / "curve.png").exists()


def test_biaxial_holds_its_confinement_and_fits_mohr_coulomb(tmp_path):
    subprocess.run(
        [sys.executable, "-m", "smsdem", "lab", "biaxial", "--rock", "paper-black", "--out", str(tmp_path), "--confining", "2e6,5e6",
         "--width", "12.5mm", "--height", "25mm", "--seed", "1", "--quiet"],
        check=True, capture_output=True,
    )
    s = json.loads((tmp_path / "summary.json").read_text())
    low, high = s["peak_stress_pa"]
    assert high > low > 2e6, "confinement strengthens the rock"
    assert s["specimen_failed"] == [True, True], "each stopped past its peak, not at max_strain"
    assert len(s["warnings"]) == 1 and s["warnings"][0].startswith("the specimen is 10 grains across"), "its size alone"
    assert s["friction_angle_deg"] > 0 and s["envelope_cohesion_pa"] > 0
    fit = strength.mohr_coulomb_fit([2e6, 5e6], [low, high])
    assert s["envelope_cohesion_pa"] == pytest.approx(fit.cohesion_pa)
    assert s["envelope_ucs_pa"] == pytest.approx(fit.ucs_pa)
    _assert_pngs(tmp_path / "figures", "curve", "envelope", "dilatancy", "cracks_2MPa", "cracks_5MPa")
    assert s["platen_speed_m_per_s"] == 0.05 and 0.1 < s["porosity"] < 0.3
    compaction = []
    for k, sigma3 in enumerate((2, 5)):
        curve = np.genfromtxt(tmp_path / f"curve_{sigma3}MPa.csv", delimiter=",", names=True)
        # The uniaxial test's curve.csv columns first, in its order.
        assert curve.dtype.names[:5] == ("axial_strain", "lateral_strain", "axial_stress_pa", "cracks_tensile", "cracks_shear")
        assert (s["cracks_tensile"][k], s["cracks_shear"][k]) == (curve["cracks_tensile"][-1], curve["cracks_shear"][-1])
        # Each test's crack log, one row a broken bond, as a cut's cracks.csv has it: the summary's counts.
        cracks = np.genfromtxt(tmp_path / f"cracks_{sigma3}MPa.csv", delimiter=",", names=True, dtype=None, encoding="utf-8")
        assert (cracks["mode"] == "tensile").sum() == s["cracks_tensile"][k] > 0
        assert (cracks["mode"] == "shear").sum() == s["cracks_shear"][k]
        strain, stress, held = curve["axial_strain"], curve["axial_stress_pa"], curve["confining_stress_pa"]
        lateral, volumetric = curve["lateral_strain"], curve["volumetric_strain"]
        # The servo holds the side walls at the confining stress while the platens load.
        assert np.median(held) == pytest.approx(sigma3 * 1e6, rel=0.05)
        assert np.allclose(volumetric, strain - lateral)
        # A cracking rock dilates: it compacts first, starts to dilate before its peak stress and
        # ends larger than it began; more confinement compacts it further before it does.
        early = len(strain) // 10
        assert 0 < lateral[early] < 0.5 * strain[early], "a Poisson's ratio in (0, 0.5) while elastic"
        assert np.argmax(volumetric) < np.argmax(stress) and volumetric[-1] < 0 < volumetric.max()
        compaction.append(volumetric.max())
    assert compaction[1] > compaction[0]
    # Each confinement's failed specimen for ParaView: its own collection, intact bonds and cracks.
    for sigma3 in (2, 5):
        parts = {Path(d.get("file")).name for d in ET.parse(tmp_path / f"snapshots_{sigma3}MPa.pvd").iter("DataSet")}
        assert parts == {f"particles_{sigma3}MPa.vtp", f"bonds_{sigma3}MPa.vtp", f"cracks_{sigma3}MPa.vtp"}


class _ScriptedTest:
    """A stand-in for a simulation under a platen: each step gives the next load and the cracks so
    far, each at a distance from the specimen's centre (m)."""

    def __init__(self, loads, cracks):
        self.script, self.k = list(zip(loads, cracks)), -1
        self.cracks = self._log([])

    @staticmethod
    def _log(distances):
        log = np.zeros(len(distances), dtype=[("mode", object), ("x", float), ("y", float)])
        log["mode"], log["x"] = "tensile", distances
        return log

    def step(self, n):
        self.k += 1
        cracks = self.script[self.k][1]
        self.cracks = self._log(cracks if isinstance(cracks, list) else [0.0] * cracks)

    def measure(self):
        return 1e-4 * (self.k + 1), self.script[self.k][0], 0.0


def test_a_load_drop_with_no_bond_broken_is_settling_not_failure():
    # The load falls below half at the third record with no crack (a particle slipping under a platen),
    # rises past it, and falls again once bonds break: the test stops only at the second drop.
    sim = _ScriptedTest(loads=[1.0, 2.0, 0.8, 3.0, 4.0, 1.5, 9.0], cracks=[0, 0, 0, 0, 2, 5, 5])
    (strain, load, _, tensile, _), failed = lab_loading.load_to_failure(sim, 1, sim.measure, 0.5, 1.0, False)
    assert list(load) == [1.0, 2.0, 0.8, 3.0, 4.0, 1.5] and load.max() == 4.0 and tensile[-1] == 5 and failed


def test_a_test_reaching_its_max_strain_has_not_failed_unless_it_failed_on_that_record():
    # Strain 1e-4 a record: the max_strain of 5e-4 is reached at the fifth.
    rising = _ScriptedTest(loads=[1.0, 2.0, 3.0, 4.0, 5.0, 6.0], cracks=[0, 0, 0, 1, 1, 1])
    (_, load, _, _, _), failed = lab_loading.load_to_failure(rising, 1, rising.measure, 0.5, 5e-4, False)
    assert list(load) == [1.0, 2.0, 3.0, 4.0, 5.0] and not failed
    broken = _ScriptedTest(loads=[1.0, 2.0, 3.0, 4.0, 1.0, 6.0], cracks=[0, 0, 0, 1, 3, 3])
    (_, load, _, _, _), failed = lab_loading.load_to_failure(broken, 1, broken.measure, 0.5, 5e-4, False)
    assert list(load) == [1.0, 2.0, 3.0, 4.0, 1.0] and failed, "the drop on the last record is the failure"


def test_a_brazilian_drop_with_bonds_broken_only_under_a_jaw_is_seating_not_the_split():
    # Cracks 10 mm from the centre of a 25 mm disk (under a jaw) drop the load by more than half;
    # it climbs past that peak and drops again with a crack at the centre: the test stops there,
    # its peak the split's.
    near_jaw, centre = [0.010] * 3, [0.010] * 3 + [0.001]
    sim = _ScriptedTest(loads=[1.0, 2.0, 0.5, 3.0, 4.0, 1.0, 9.0], cracks=[0, 0, near_jaw, near_jaw, near_jaw, centre, centre])

    def split(cracks):
        return bool((np.hypot(cracks["x"], cracks["y"]) < 0.25 * 0.025).any())

    (strain, load, _, tensile, _), failed = lab_loading.load_to_failure(sim, 1, sim.measure, 0.5, 1.0, False, split)
    assert list(load) == [1.0, 2.0, 0.5, 3.0, 4.0, 1.0] and tensile[-1] == 4 and failed


def test_elastic_values_read_on_a_cracking_specimen_are_said_to_be_so():
    # A user's stiff rock with weak soft bonds: a quarter of its bonds broke before half the peak,
    # and its Poisson's ratio came out 2.9, in a summary that said nothing.
    weak = sd.Rock(name="weak", density=2700.0, contact=sd.LinearContact(modulus=25e9, stiffness_ratio=1.5),
                   bond=sd.ParallelBond(modulus=25e9, tensile_strength=30e6, cohesion=60e6, stiffness_ratio=1.5,
                                        friction_angle=30.0), soft_fraction=0.4)
    with pytest.warns(RuntimeWarning, match=r"^\d+ of the specimen's \d+ bonds \(\d+ %\) had broken by half the peak"):
        u = lab.uniaxial_compression(weak, width=0.0125, height=0.025, seed=0)
    assert not -1 < u.poisson_ratio < 1
    assert any(w.startswith("poisson_ratio ") for w in u.summary()["warnings"])
    sound = lab.uniaxial_compression(sd.PAPER_BLACK, width=0.0125, height=0.025, seed=1)
    assert sound.summary()["warnings"] == [lab_loading.size_warning(sound.specimen)] and 0 < sound.poisson_ratio < 0.5


def test_a_compression_specimen_few_grains_across_says_it_is_weaker_than_the_paper_s():
    small = sd.Specimen.rectangle(0.0125, 0.025, sd.BLACK, seed=1)
    told = lab_loading.size_warning(small)
    assert told.startswith("the specimen is 10 grains across (12.5 mm of 1.2") and "weaker and softer" in told
    assert lab_loading.size_warning(sd.Specimen.rectangle(0.025, 0.05, sd.BLACK, seed=1)) is None, "the paper's, 20 across"


def test_a_test_stopped_at_its_max_strain_before_the_specimen_failed_says_its_strength_is_a_lower_bound(capsys):
    # Closed by 0.02 % and compressed by 0.1 %: BLACK's small disk and specimen hold more (about
    # 4 MPa at some 0.1 % of closure, and 27 MPa at 0.5 % of strain).
    with pytest.warns(RuntimeWarning, match=r"^the disk had not failed when the platens' closure reached the test's "
                                            r"max_strain: the tensile strength is of the largest force it held, a lower bound"):
        t = lab.brazilian(sd.BLACK, diameter=0.0125, seed=1, max_strain=2e-4, progress=True)
    # Its progress line names what it measures: the jaws' closure over their first gap, a force per metre.
    assert re.search(r"^closure/gap 2\.\d\de-04  load .* N/m  peak .* N/m  cracks \d+$", capsys.readouterr().err, re.M)
    assert not t.failed and t.summary()["warnings"] == t.warnings() and t.summary()["specimen_failed"] is False
    with pytest.warns(RuntimeWarning, match=r"^the specimen had not failed .*: ucs_pa is the largest stress it held"):
        u = lab.uniaxial_compression(sd.BLACK, width=0.0125, height=0.025, seed=1, max_strain=1e-3)
    assert not u.failed and u.axial_stress[-1] == u.ucs_pa, "still rising when it stopped"
    assert u.summary()["specimen_failed"] is False
    assert t.strength_is_lower_bound and u.strength_is_lower_bound
    with pytest.warns(RuntimeWarning, match=r"^the specimen at 2 MPa confinement had not failed .*: its peak_stress_pa is "
                                            r"the largest stress it held \(and the envelope fitted through it\), a lower"):
        b = lab.biaxial(sd.BLACK, (2e6,), width=0.0125, height=0.025, seed=1, max_strain=1e-3)
    assert b.lower_bound_confining_pa == [2e6] and b.summary()["specimen_failed"] == [False] and b.summary()["warnings"] == b.warnings()
    assert b.curves[0].axial_stress[-1] == b.peak_stress_pa[0], "still rising when it stopped"
    sound = lab.brazilian(sd.BLACK, diameter=0.0125, seed=1)
    assert sound.summary()["warnings"] == [] and sound.summary()["specimen_failed"] and not sound.strength_is_lower_bound


def test_a_lab_test_gives_the_same_numbers_on_one_thread_or_two():
    one, two = (lab.brazilian(sd.BLACK, diameter=0.0125, seed=1, threads=n) for n in (1, 2))
    assert np.array_equal(one.force, two.force) and np.array_equal(one.specimen.positions, two.specimen.positions)
    assert one.tensile_strength_pa == two.tensile_strength_pa
    with pytest.raises(ValueError, match=r"^threads: "):
        lab.uniaxial_compression(sd.BLACK, width=0.0125, height=0.025, threads=0)
