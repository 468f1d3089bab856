"""A rock of one's own, in a file: saved and loaded whole, named by --rock and by a case, kept in
case.json, so that a calibrated rock is cut and tested as the presets are."""

import dataclasses
import json
import re
import subprocess
import sys

import pytest

import smsdem as sd
from smsdem.materials import rock_named
from smsdem.sweeps import case_name, expand

MINE = """name = "mine (a 45 MPa sulfide)"
density = "2.9g/cm3"
soft_fraction = 0.6
bond_gap = "0.3mm"

[contact]
modulus = "1.4GPa"

[bond]
modulus = "13GPa"
tensile_strength = "110MPa"
cohesion = "560MPa"
friction_angle = 21
"""


def test_a_rock_saved_loads_as_the_same_rock_with_its_lab_values(tmp_path):
    loaded = sd.Rock.load(sd.BLACK.save(tmp_path / "black.json"))
    assert loaded == sd.BLACK and loaded.name == sd.BLACK.name
    assert dict(loaded.macro) == dict(sd.BLACK.macro), "what it achieved in the lab travels with it"
    assert rock_named(str(tmp_path / "black.json")) == sd.BLACK == rock_named(tmp_path / "black.json")
    with pytest.raises(ValueError, match=r"^path: a rock is saved as JSON, to a \.json file, got .*black\.toml$"):
        sd.BLACK.save(tmp_path / "black.toml")


def test_a_rock_file_edited_since_its_lab_values_were_measured_drops_them(tmp_path):
    values = json.loads(sd.BLACK.save(tmp_path / "black.json").read_text())
    values["bond"]["tensile_strength"] *= 2
    (tmp_path / "STRONGER.JSON").write_text(json.dumps(values))
    with pytest.warns(UserWarning, match=r"its lab values \(macro\) were measured with another bond; they are dropped"):
        stronger = rock_named(str(tmp_path / "STRONGER.JSON"))  # a suffix in capitals is a rock file too
    assert stronger.macro == {} and stronger.bond.tensile_strength == 2 * sd.BLACK.bond.tensile_strength


def test_a_rock_file_in_toml_takes_units_and_the_laws_as_tables(tmp_path):
    (tmp_path / "mine.toml").write_text(MINE)
    rock = sd.Rock.load(tmp_path / "mine.toml")
    assert (rock.density, rock.bond_gap, rock.contact.modulus, rock.bond.tensile_strength) == (2900.0, 3e-4, 1.4e9, 110e6)
    assert rock.r_min == sd.BLACK.r_min and rock.macro == {}, "what it leaves out takes a Rock's defaults"
    (tmp_path / "bare.toml").write_text(MINE.replace('name = "mine (a 45 MPa sulfide)"\n', ""))
    assert sd.Rock.load(tmp_path / "bare.toml").name == "bare", "unnamed, it is named by its file"
    # Its lab values, as a lab reports them, give the cutting theory of a case of it.
    (tmp_path / "measured.toml").write_text(MINE + '[macro]\ncohesion_pa = "12MPa"\nfriction_angle_deg = 35\n'
                                                   'tensile_strength_pa = "4.5MPa"\n')
    measured = sd.Rock.load(tmp_path / "measured.toml")
    assert dict(measured.macro) == {"cohesion_pa": 12e6, "friction_angle_deg": 35.0, "tensile_strength_pa": 4.5e6}
    from smsdem import theory

    assert theory.for_cut(measured.macro, 3e-3, 15.0, 0.5) is not None and theory.for_cut(rock.macro, 3e-3, 15.0, 0.5) is None


@pytest.mark.parametrize("text, message", [
    (MINE.replace("friction_angle = 21", "friction = 21"), r"unknown keys bond\.friction \(known: bond\.modulus, "),
    (MINE.replace('cohesion = "560MPa"\n', ""), r"no bond\.cohesion given$"),
    (MINE.replace("[contact]\n", "").replace('modulus = "1.4GPa"\n', ""), r"no contact given$"),
    (MINE.replace("soft_fraction", "soft_fractoin"), r"unknown keys soft_fractoin \(known: name, density, "),
    # A PFC user's names, in every table at once, each with the key that holds it here.
    ('density = 2700\n[contact]\nemod = 25e9\n[bond]\npb_emod = 25e9\npb_ten = 3e7\npb_coh = 6e7\n',
     r"unknown keys contact\.emod, bond\.pb_coh, bond\.pb_emod, bond\.pb_ten \(known: .*\); PFC's names: contact\.emod "
     r"is contact\.modulus, bond\.pb_coh is bond\.cohesion, bond\.pb_emod is bond\.modulus, bond\.pb_ten is bond\.tensile_strength$"),
    # A table that is not one still lets the others' names be listed.
    ('density = 2700\ncontact = 3\n[bond]\npb_ten = 3e7\n', r"unknown keys bond\.pb_ten \(known: .*\); PFC's names: bond\.pb_ten is"),
    (MINE.replace('"1.4GPa"', "1.4"), r"bad\.toml: contact\.modulus: 1\.4 Pa is implausibly small"),
    ("density = [", r"^rock: cannot read the rock file .*bad\.toml"),
])
def test_a_bad_rock_file_is_refused_naming_the_key(tmp_path, text, message):
    (tmp_path / "bad.toml").write_text(text)
    with pytest.raises(ValueError, match=message):
        sd.Rock.load(tmp_path / "bad.toml")


def test_a_case_keeps_an_own_rock_whole_in_case_json_and_a_case_file_finds_its_rock_beside_it(tmp_path):
    (tmp_path / "mine.toml").write_text(MINE)
    (tmp_path / "case.toml").write_text('rock = "mine.toml"\nscale = 0.1\n')
    case = sd.Case.from_toml(tmp_path / "case.toml")
    mine = sd.Rock.load(tmp_path / "mine.toml")
    assert case.rock == mine and case.material == mine and case.rock_name == "mine (a 45 MPa sulfide)"
    assert sd.Case(rock=mine, scale=0.1) == case == sd.Case(rock=mine.to_dict(), scale=0.1)
    # case.json holds all of the rock: the case it reads back is this one, without the rock file.
    again = sd.Case.from_mapping(json.loads(json.dumps(dataclasses.asdict(case))))
    assert again == case and again.rock.bond == mine.bond
    assert case_name(case) == "mine-a-45-MPa-sulfide-0MPa-1mps-scale0.1-10mm-seed1"
    assert sd.Case(rock="white").rock == "white" and sd.Case().material is sd.BLACK, "a preset stays its name"
    assert sd.Case(rock=sd.WHITE) == sd.Case(rock="white") and sd.Case(rock=sd.WHITE).rock == "white", "a preset's Rock too"
    (tmp_path / "typo.toml").write_text('rock = "blak"\n')
    with pytest.raises(ValueError, match=r"^rock: one of black, .* got 'blak'$"):
        sd.Case.from_toml(tmp_path / "typo.toml")


def test_a_run_of_an_own_rock_names_the_field_another_case_changes(tmp_path):
    (tmp_path / "mine.toml").write_text(MINE)
    mine = sd.Rock.load(tmp_path / "mine.toml")
    (tmp_path / "run").mkdir()
    (tmp_path / "run" / "case.json").write_text(json.dumps(dataclasses.asdict(sd.Case(rock=mine, scale=0.1))))
    # Its lab values are not what the case computes: re-measured, it is the same case.
    assert sd.Case(rock=dataclasses.replace(mine, macro={"ucs_pa": 45e6}), scale=0.1).differences(tmp_path / "run") == []
    weaker = dataclasses.replace(mine, bond=dataclasses.replace(mine.bond, cohesion=5e8))
    assert sd.Case(rock=weaker, scale=0.1).differences(tmp_path / "run") == ["rock.bond.cohesion 560000000.0 there, 500000000.0 here"]


def test_a_sweep_file_finds_its_rock_files_beside_it_and_names_folders_by_the_rock(tmp_path):
    (tmp_path / "mine.toml").write_text(MINE)
    cases = expand({"base": {"scale": 0.1}, "product": {"rock": ["black", "mine.toml"]}}, tmp_path)
    assert list(cases) == ["black-0MPa-1mps-scale0.1-10mm-seed1", "mine-a-45-MPa-sulfide-0MPa-1mps-scale0.1-10mm-seed1"]
    odd = dataclasses.replace(sd.Rock.load(tmp_path / "mine.toml"), name="(!)")
    assert case_name(sd.Case(rock=odd, scale=0.1)) == "rock-0MPa-1mps-scale0.1-10mm-seed1"


def test_the_cli_tests_and_cuts_a_rock_file_and_calibrate_writes_one(tmp_path):
    (tmp_path / "mine.toml").write_text(MINE)
    run = lambda *argv: subprocess.run([sys.executable, "-m", "smsdem", *argv, "--quiet"], capture_output=True, text=True)
    done = run("lab", "brazilian", "--rock", str(tmp_path / "mine.toml"), "--diameter", "12.5mm", "--out", str(tmp_path / "bz"))
    assert done.returncode == 0, done.stderr
    assert json.loads((tmp_path / "bz" / "summary.json").read_text())["rock"] == "mine (a 45 MPa sulfide)"
    done = run("cut", "--rock", str(tmp_path / "mine.toml"), "--scale", "0.05", "--distance", "1mm", "--out", str(tmp_path / "cut"))
    assert done.returncode == 0, done.stderr
    s = json.loads((tmp_path / "cut" / "summary.json").read_text())
    assert s["case"]["rock"] == "mine (a 45 MPa sulfide)"
    assert sd.Case.from_folder(tmp_path / "cut").material == sd.Rock.load(tmp_path / "mine.toml")
    refused = run("cut", "--rock", "granite", "--out", str(tmp_path / "none"))
    assert refused.returncode == 2 and "argument --rock: one of black, paper-black, paper-white, white, a rock file" in refused.stderr
    assert not (tmp_path / "none").exists()
    targets = tmp_path / "targets.toml"
    targets.write_text('ucs_pa = "45MPa"\ntensile_strength_pa = "4.5MPa"\nyoung_modulus_pa = "12GPa"\n')
    done = run("calibrate", "--targets", str(targets), "--start", str(tmp_path / "mine.toml"), "--trials", "1",
               "--width", "12.5mm", "--height", "25mm", "--diameter", "12.5mm", "--disks", "1", "--name", "mine, fitted", "--threads", "1",
               "--out", str(tmp_path / "cal"))
    assert done.returncode in (0, 3), done.stderr  # 3: a target missed, as one trial may
    s = json.loads((tmp_path / "cal" / "summary.json").read_text())
    calibrated = sd.Rock.load(tmp_path / "cal" / s["rock_file"])
    assert calibrated.name == "mine, fitted"
    # Its lab values hold a tensile strength but no envelope: Evans's formula for its cuts, and why not Nishimatsu's.
    done = run("cut", "--rock", str(tmp_path / "cal" / "rock.json"), "--scale", "0.05", "--distance", "1mm", "--out",
               str(tmp_path / "cut-fitted"))
    assert done.returncode == 0, done.stderr
    theory = next(line for line in done.stdout.splitlines() if line.startswith("cutting theory"))
    assert re.search(r": Evans \d+\.\d\d kN/m; left out Nishimatsu's: the rock's lab values \(Rock.macro\) hold no "
                     r"cohesion_pa or friction_angle_deg \(smsdem.calibrate.lab_values measures them\)$", theory), theory
    assert calibrated.bond.modulus == s["bond_modulus_pa"] and calibrated.macro["ucs_pa"] == s["achieved"]["ucs_pa"]
    assert (s["start"], s["best_trial"], s["seeds"], s["disk_seeds"], s["width_m"]) == ("mine (a 45 MPa sulfide)", 0, [0], [0], 0.0125)
    assert s["targets"] == {"ucs_pa": 45e6, "tensile_strength_pa": 4.5e6, "young_modulus_pa": 12e9}
