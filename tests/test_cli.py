import json
import re
import shutil
import subprocess
import sys

import smsdem


def test_version_and_help():
    out = subprocess.run([sys.executable, "-m", "smsdem", "--version"], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == f"smsdem {smsdem.__version__}"
    out = subprocess.run(["smsdem", "--help"], capture_output=True, text=True, check=True)
    assert "usage: smsdem" in out.stdout


import pytest

from smsdem.cli import main
from smsdem.units import quantity


@pytest.mark.parametrize("text, unit, expected", [
    ("20MPa", "Pa", 20e6), ("20 MPa", "Pa", 20e6), ("2e7", "Pa", 2e7), (30e6, "Pa", 30e6), ("150bar", "Pa", 15e6),
    ("15mm", "m", 0.015), ("0.1", "m", 0.1), ("1m/s", "m/s", 1.0), ("500mm/s", "m/s", 0.5), ("5ms", "s", 5e-3),
    ("20 kpa", "Pa", 2e4), ("20MPA", "Pa", 20e6), ("100mD", "m^2", 9.869233e-14), ("1D", "m^2", 9.869233e-13),
    ("5Min", "s", 300.0), ("1M/S", "m/s", 1.0),  # a capital M where m is no prefix
    ("1e-13m^2", "m^2", 1e-13), ("1e-13 m2", "m^2", 1e-13), ("60deg", "degrees", 60.0), ("0.5 rad", "degrees", 28.64788976),
])
def test_quantities_take_si_numbers_or_unit_suffixes(text, unit, expected):
    assert quantity("x", text, unit) == pytest.approx(expected)


@pytest.mark.parametrize("text, unit, meant", [
    ("20mPa", "Pa", "MPa"), ("20mpa", "Pa", "MPa"), ("3Mm", "m", "mm"), ("100MD", "m^2", "mD"), ("5MS", "s", "ms"),
])
def test_quantities_refuse_milli_for_mega_and_back(text, unit, meant):
    """SI prefixes are case-sensitive where it matters: a millipascal read as a megapascal would be
    a factor of 1e9 taken in silence."""
    with pytest.raises(ValueError, match=f"did you mean '{meant}'"):
        quantity("x", text, unit)


@pytest.mark.parametrize("text, message", [
    ("abc", "scale: expected a number (dimensionless, e.g. 0.5), got 'abc'"),
    ("0.2mm", "scale: a dimensionless number takes no unit, got '0.2mm'"),
])
def test_a_dimensionless_quantity_is_refused_without_a_unit_to_suggest(text, message):
    with pytest.raises(ValueError, match=f"^{re.escape(message)}$"):
        quantity("scale", text, "-")


@pytest.mark.parametrize("argv, message", [
    (["--pressure", "abc"], "pressure: expected a number in Pa"),
    (["--pressure", "20mm"], "pressure: unknown unit 'mm'"),
    (["--pressure", "-5MPa"], "pressure: must be >= 0 (Pa), got -5000000.0"),
    (["--speed", "-.5m/s"], "speed: must be > 0 (m/s), got -0.5"),
    (["--speed", "-1"], "speed: must be > 0"),
    (["--scale", "2"], "scale: must be in (0, 1] (-), got 2.0"),
    (["--distance", "2m"], "distance: cutting 2.0 m would bring the tool to the fixed right edge"),
    (["--permeability", "1mm"], "permeability: unknown unit 'mm'"),
    (["--scale", "0.05", "--permeability", "1e-8"], "smsdem cut: permeability: k = 1.000e-8 m^2 gives a pressure diffusivity"),
    (["--scale", "0.01"], "scale: 0.01 makes the block 1.2 mm high, under four diameters"),
    (["--dry", "--pressure", "20MPa"], "pressure: 2e+07 Pa acts on the rock only through its pore water"),
    (["--snapshot-interval", "0"], "snapshot_interval: must be > 0 (s), got 0.0"),
])
def test_cut_rejects_bad_values_naming_them(argv, message, tmp_path, capsys):
    with pytest.raises(SystemExit) as e:
        main(["cut", *argv, "--out", str(tmp_path / "run")])
    assert message in str(e.value) and not (tmp_path / "run").exists()


@pytest.mark.parametrize("argv, message", [
    (["cut", "--threads", "0"], "argument --threads: a whole number >= 1 (leave it out for all cores), got '0'"),
    (["paper", "--threads", "two"], "argument --threads: a whole number >= 1 (leave it out for all cores), got 'two'"),
    (["lab", "brazilian", "--jaw-ratio", "curved"],
     "argument --jaw-ratio: the jaws' radius over the disk's (e.g. 1.5), or flat, got 'curved'"),
])
def test_options_argparse_reads_are_refused_in_the_command_lines_words(argv, message, capsys):
    with pytest.raises(SystemExit) as e:
        main(argv)
    assert e.value.code == 2 and message in capsys.readouterr().err


def test_a_negative_value_is_glued_to_its_option_but_nothing_after_a_double_dash():
    from smsdem.cli import _glued

    assert _glued(["cut", "--pressure", "-5MPa", "--speed", "1"]) == ["cut", "--pressure=-5MPa", "--speed", "1"]
    assert _glued(["run", "--overwrite", "--", "-1.toml"]) == ["run", "--overwrite", "--", "-1.toml"]
    assert _glued(["run", "--", "--out", "-1"]) == ["run", "--", "--out", "-1"]


def test_paper_refuses_a_scale_of_zero_saying_the_range(tmp_path):
    with pytest.raises(SystemExit, match=r"^smsdem paper: --scale: must be in \(0, 1\] \(-\), got 0\.0$"):
        main(["paper", "--scale", "0", "--out", str(tmp_path / "paper")])


def test_run_refuses_unknown_keys_in_a_case_file(tmp_path):
    case = tmp_path / "case.toml"
    case.write_text('rock = "black"\npresure = "20MPa"\n')
    with pytest.raises(SystemExit, match="unknown keys presure"):
        main(["run", str(case)])


def test_run_refuses_a_flag_given_as_a_string(tmp_path):
    case = tmp_path / "case.toml"
    case.write_text('dry = "yes"\nscale = 0.05\ndistance = "0.5mm"\n')
    with pytest.raises(SystemExit, match="dry: true or false, got 'yes'"):
        main(["run", str(case), "--out", str(tmp_path / "run")])


def test_cut_writes_its_result_folder(tmp_path):
    out = tmp_path / "run"
    assert main(["cut", "--scale", "0.1", "--distance", "3mm", "--pressure", "10MPa", "--out", str(out)]) == 0
    s = json.loads((out / "summary.json").read_text())
    assert s["case"]["ambient_pressure_pa"] == 10e6 and s["cut_distance_m"] == pytest.approx(3e-3, rel=1e-3)
    assert s["case"]["depth_m"] == pytest.approx(1.5e-3)
    # Without its figures and snapshots (as a killed run leaves it), redraw writes them again.
    drawn = {p.relative_to(out): p.read_bytes() for p in out.rglob("*") if p.suffix in (".png", ".vtp", ".pvd")}
    assert any(p.suffix == ".png" for p in drawn) and any(p.suffix == ".vtp" for p in drawn)
    for p in drawn:
        (out / p).unlink()
    assert main(["redraw", str(out)]) == 0
    vtk = {p: b for p, b in drawn.items() if p.suffix != ".png"}  # the PNGs are compared by name
    assert {p.relative_to(out) for p in out.rglob("*") if p.suffix in (".png", ".vtp", ".pvd")} == set(drawn)
    assert all((out / p).read_bytes() == b for p, b in vtk.items())
    with pytest.raises(SystemExit, match="neither result.npz nor sweep.csv here"):
        main(["redraw", str(tmp_path)])


def test_a_warning_is_one_line_of_the_command_not_python_s_source_line(tmp_path, capsys, monkeypatch):
    import warnings

    from smsdem.cli import cutting

    monkeypatch.setattr(cutting, "_run_case", lambda case, out, args, again: warnings.warn("the block broke", RuntimeWarning) or 0)
    assert main(["cut", "--out", str(tmp_path / "run")]) == 0
    assert capsys.readouterr().err == "smsdem: the block broke\n"


def test_a_cut_too_short_to_engage_says_how_far_to_cut(tmp_path, capsys):
    assert main(["cut", "--scale", "0.05", "--distance", "0.5mm", "--out", str(tmp_path / "run")]) == 0
    s = json.loads((tmp_path / "run" / "summary.json").read_text())
    assert s["mean_force_n_per_m"] is None
    engage = s["case"]["engage_distance_m"]
    assert engage > 0.5e-3
    said = capsys.readouterr()
    assert (f"smsdem: no forces to average: the cut engages (the tool in the rock to its full depth) at {engage * 1e3:.2f} "
            "mm of advance and this run cuts 0.50 mm; cut further\n") in said.err
    # Said before the packing: what runs, and where.
    assert said.out.startswith(f"smsdem: black at 20 MPa, a 15 x 6 mm block (scale 0.05), cut 0.75 mm deep over 0.5 mm "
                               f"at 1 m/s, into {tmp_path / 'run'}\n")
    assert s["warnings"][0].startswith("no forces to average")
    assert (f"{s['fragments']} chips ({s['fragments_in_place']} cracked free in place); {s['particles']} particles, fluid on "
            in said.out), "the report line"
    assert "mean force -, mean peak - (0 peaks), thrust (-Fy) -, specific energy " in said.out, "no forces, said as -"
    assert s["tool_work_shares"] is None and "the local damping took" not in said.out, "the tool never touched the rock"
    (shallow,) = s["warnings"][1:]  # scale 0.05: 0.75 mm deep, under a grain of 1-1.5 mm
    assert re.fullmatch(r"the cutting depth of 0.75 mm is less than the rock's mean grain \(1\.2\d mm across\): the tool "
                        r"scrapes single grains, and the forces are not those of a cut of the rock", shallow)


def test_calibrate_refuses_bad_targets_and_options_before_any_trial(tmp_path):
    targets = tmp_path / "black.toml"
    targets.write_text("ucs_pa = 33.73e6\ntensile_strength_pa = 3.84e6\nyoung_modulus_pa = 9.85e9\nfriction_angle_deg = 32.19\n")
    cases = [
        (["--targets", str(tmp_path / "none.toml")], "smsdem calibrate: --targets: "),
        (["--targets", str(targets), "--confining", "2MPa,10mm"], "--confining: unknown unit 'mm'"),
        (["--targets", str(targets), "--specimens", "0"], "--specimens: at least 1, got 0"),
        (["--targets", str(targets), "--threads", "1", "--workers", "2"], "--threads: the lab tests run here on threads only"),
    ]
    for argv, message in cases:
        with pytest.raises(SystemExit) as e:
            main(["calibrate", *argv, "--out", str(tmp_path / "cal")])
        assert message in str(e.value)
    assert not (tmp_path / "cal").exists()


@pytest.fixture
def no_packing(monkeypatch):
    """Packing a specimen fails the test: what is refused must be refused before any work."""
    def pack(*args, **kw):
        raise AssertionError("a specimen was packed")

    monkeypatch.setattr("smsdem.specimen.Specimen.pack", pack)


def test_an_out_that_is_a_file_is_refused_before_any_work(tmp_path, no_packing):
    taken = tmp_path / "taken"
    taken.write_text("")
    case = tmp_path / "case.toml"
    case.write_text("scale = 0.05\n")
    targets = tmp_path / "targets.toml"
    targets.write_text("ucs_pa = 33.73e6\ntensile_strength_pa = 3.84e6\nyoung_modulus_pa = 9.85e9\n")
    cases = tmp_path / "cases.toml"
    cases.write_text("[base]\nscale = 0.05\n[product]\npressure = [0, 1e6]\n")
    for argv in (["cut"], ["run", str(case)], ["lab", "ucs"], ["lab", "brazilian"], ["lab", "biaxial"], ["paper"],
                 ["calibrate", "--targets", str(targets)], ["sweep", str(cases), "--workers", "1"]):
        with pytest.raises(SystemExit, match=f"^smsdem {argv[0]}.*: --out: {taken} is a file, not a folder$"):
            main([*argv, "--out", str(taken)])
    own = tmp_path / "own.toml"
    own.write_text(f"out = '{taken}'\n[base]\nscale = 0.05\n[product]\npressure = [0, 1e6]\n")
    with pytest.raises(SystemExit, match=f"^smsdem sweep: out: {taken} is a file"):
        main(["sweep", str(own), "--workers", "1"])


def test_a_folder_holding_an_earlier_run_is_refused_before_any_work_unless_overwritten(tmp_path, no_packing):
    # A lab test's folder and a killed cut's: each would be replaced, and mixed with the new run's files.
    lab, cut = tmp_path / "ucs", tmp_path / "cut"
    (lab / "figures").mkdir(parents=True)
    (lab / "summary.json").write_text("{}")
    (lab / "figures" / "curve.png").write_text("")
    cut.mkdir()
    (cut / "case.json").write_text("{}")
    case = tmp_path / "case.toml"
    case.write_text("scale = 0.05\n")
    for argv in (["cut"], ["run", str(case)], ["lab", "ucs"], ["lab", "brazilian"], ["lab", "biaxial"]):
        with pytest.raises(SystemExit, match=rf"^smsdem {argv[0]}.*: --out: {lab} holds an earlier run \(summary.json\); "
                                             r"give another folder or --overwrite to replace it$"):
            main([*argv, "--out", str(lab)])
    with pytest.raises(SystemExit, match=rf"holds an earlier run \(case.json\); give another folder, go on with it "
                                         rf"\(smsdem cut --resume {cut}\), or --overwrite"):
        main(["cut", "--out", str(cut)])
    assert (lab / "summary.json").exists() and (lab / "figures" / "curve.png").exists()
    # Overwritten, the earlier run's files go before the new run starts (here, refused at its packing).
    with pytest.raises(AssertionError, match="a specimen was packed"):
        main(["lab", "ucs", "--out", str(lab), "--overwrite"])
    assert sorted(p.name for p in lab.iterdir()) == []


def test_the_lab_tests_and_calibrate_write_into_runs_by_default_as_a_cut_does(tmp_path, monkeypatch, no_packing):
    # Their default folders, each holding an earlier run: refused by name before any work.
    monkeypatch.chdir(tmp_path)
    targets = tmp_path / "targets.toml"
    targets.write_text("ucs_pa = 33.73e6\ntensile_strength_pa = 3.84e6\nyoung_modulus_pa = 9.85e9\n")
    for argv, folder in ((["lab", "ucs"], "ucs"), (["lab", "brazilian"], "brazilian"), (["lab", "biaxial"], "biaxial"),
                         (["calibrate", "--targets", str(targets)], "calibrate")):
        (tmp_path / "runs" / folder).mkdir(parents=True)
        (tmp_path / "runs" / folder / "summary.json").write_text("{}")
        with pytest.raises(SystemExit, match=rf"^smsdem {argv[0]}.*: --out: runs/{folder} holds an earlier run"):
            main(argv)


def test_case_run_from_python_refuses_an_earlier_run_as_the_cli_does(tmp_path, no_packing):
    from smsdem.case import Case

    out = tmp_path / "cut"
    (out / "figures").mkdir(parents=True)
    (out / "case.json").write_text("{}")
    (out / "figures" / "forces.png").write_text("")
    (out / "notes.txt").write_text("mine")
    # What writes killed midway leave: each file is written beside itself, then renamed.
    for leftover in ("summary.json.tmp", "force_history.csv.tmp", "checkpoint.npz.tmp.npz", "case.json.123.tmp"):
        (out / leftover).write_text("")
    (out / "notes.json.tmp").write_text("mine too")  # no run's file: kept
    with pytest.raises(ValueError, match=rf"^out: {out} holds an earlier run \(case.json\); give another folder, "
                                         r"resume=True to go on with it, or overwrite=True to replace it$"):
        Case(scale=0.05).run(out, progress=False)
    assert (out / "figures" / "forces.png").exists()
    # Replaced: that run's files go before the packing, what the user put there stays.
    with pytest.raises(AssertionError, match="a specimen was packed"):
        Case(scale=0.05).run(out, progress=False, overwrite=True)
    assert sorted(p.name for p in out.iterdir()) == ["notes.json.tmp", "notes.txt"]


def test_an_out_that_cannot_be_made_is_refused_in_one_line_and_a_refused_run_makes_none(tmp_path, no_packing):
    taken = tmp_path / "taken"
    taken.write_text("")
    with pytest.raises(SystemExit, match=rf"^smsdem cut: --out: cannot make the folder {taken}/run: Not a directory$"):
        main(["cut", "--out", str(taken / "run")])
    with pytest.raises(AssertionError, match="a specimen was packed"):
        main(["cut", "--out", str(tmp_path / "new" / "run")])
    assert not (tmp_path / "new").exists()


@pytest.mark.parametrize("argv, message", [
    (["lab", "ucs", "--width", "10", "--height", "20"], "smsdem lab ucs: width: 10 m for a lab specimen, at most 1 m"),
    (["lab", "ucs", "--width", "25"], "smsdem lab ucs: width: 25 m for a lab specimen, at most 1 m (the paper's are 25 x 50 "
                                      "mm and a 25 mm disk): is a length in mm given as m? (25 mm is 0.025 m)"),
    (["lab", "brazilian", "--diameter", "25"], "smsdem lab brazilian: diameter: 25 m for a lab specimen"),
    (["lab", "brazilian", "--jaw-ratio", "0.5"], "smsdem lab brazilian: jaw_ratio: the jaws must be wider"),
    (["sweep", "{cases}", "--retries", "-1"], "smsdem sweep: retries: a whole number >= 0"),
])
def test_a_refused_value_is_one_line_not_a_traceback(argv, message, tmp_path):
    cases = tmp_path / "cases.toml"
    cases.write_text("[base]\nscale = 0.05\n[product]\npressure = [0, 1e6]\n")
    with pytest.raises(SystemExit) as e:
        main([a.format(cases=cases) for a in argv] + ["--out", str(tmp_path / "out")])
    assert str(e.value).startswith(message)


@pytest.mark.parametrize("argv, message", [
    (["cut", "--pressure", "20"], "smsdem cut: pressure: 20 Pa is implausibly small"),
    (["lab", "biaxial", "--confining", "2,5"], "smsdem lab biaxial: confining: 2 Pa is implausibly small"),
    (["lab", "brazilian", "--platen-speed", "25"], "smsdem lab brazilian: platen_speed: 25 m/s is faster"),
])
def test_pressures_and_platen_speeds_without_units_are_refused_before_packing(argv, message, tmp_path, no_packing):
    with pytest.raises(SystemExit) as e:
        main([*argv, "--out", str(tmp_path / "out")])
    assert str(e.value).startswith(message)


@pytest.mark.parametrize("argv, message", [
    (["--depth", "15mm"], "smsdem cut: depth: 0.015 m is more than half the block's height (0.024 m)"),
    (["--depth", "0"], "smsdem cut: depth: must be > 0 (m)"),
    (["--height", "8mm", "--depth", "5mm"], "smsdem cut: depth: 0.005 m is more than half the block's height (0.008 m)"),
    (["--height", "2mm"], "smsdem cut: height: 2 mm is under four diameters of the black rock's largest disks"),
    (["--width", "25mm"], "smsdem cut: distance: cutting 0.02 m would bring the tool to the fixed right edge of the 0.025 m"),
    (["--tool-friction", "-0.1"], "smsdem cut: tool_friction: must be >= 0 (-)"),
    (["--damping", "1"], "smsdem cut: damping: must be in [0, 1) (-), got 1.0"),
    (["--inclination", "20"], "smsdem cut: inclination, tip_angle: the clearance face would dip 10.0 degrees"),
    (["--tip-angle", "1.05"], "smsdem cut: tip_angle: 1.05 degrees is thinner than any cutter"),
    (["--speed", "1000"], "smsdem cut: speed: 1000 m/s is faster than any cutter (at most 100 m/s"),
    (["--speed", "0.00001"], "smsdem cut: speed: 1e-05 m/s is slower than smsdem cuts (at least 0.0001 m/s"),
])
def test_a_cutter_that_cannot_cut_the_block_is_refused_before_packing(argv, message, tmp_path, no_packing):
    with pytest.raises(SystemExit) as e:
        main(["cut", *argv, "--out", str(tmp_path / "out")])
    assert str(e.value).startswith(message)


def test_the_cutters_depth_angles_and_friction_reach_the_run(tmp_path, capsys):
    out = tmp_path / "run"
    argv = ["--scale", "0.1", "--distance", "3mm", "--dry", "--depth", "2mm", "--tip-angle", "50deg", "--inclination", "40",
            "--tool-friction", "0.2", "--damping", "0.2", "--width", "25mm", "--height", "15mm", "--snapshot-interval", "1ms", "--quiet"]
    assert main(["cut", *argv, "--out", str(out)]) == 0
    said = capsys.readouterr()
    assert " mm |" not in said.err and "smsdem: black" not in said.out, "--quiet: no progress bar, no case line"
    damping = round(100 * json.loads((out / "summary.json").read_text())["tool_work_shares"]["damping"])
    assert f"; the local damping took {damping} % of the work), cracks " in said.out, "the damping's share of SE"
    frames = re.findall(r'timestep="([^"]+)"', (out / "snapshots.pvd").read_text())
    assert len(set(frames)) == 4, "settled, then every 1 ms of the 3 ms that 3 mm take at 1 m/s, the last the end"
    s = json.loads((out / "summary.json").read_text())["case"]
    assert (s["width_m"], s["height_m"]) == pytest.approx((0.025, 0.015), abs=1e-3)  # to a grain: the packed block
    assert (s["depth_m"], s["tip_angle_deg"], s["inclination_deg"], s["tool_friction"], s["damping"]) == \
        (0.002, 50.0, 40.0, 0.2, 0.2)
    assert s["rake_angle_deg"] == 90 - 40 - 50 / 2
    request = json.loads((out / "case.json").read_text())
    assert (request["depth"], request["tip_angle"], request["inclination"], request["tool_friction"], request["damping"]) == \
        (0.002, 50, 40, 0.2, 0.2)


def test_a_checkpoint_interval_of_zero_is_refused_before_packing(tmp_path, no_packing):
    with pytest.raises(SystemExit, match=r"^smsdem cut: checkpoint_every: must be > 0 \(s\), got 0\.0$"):
        main(["cut", "--checkpoint-every", "0", "--out", str(tmp_path / "run")])


TINY = ["--scale", "0.05", "--distance", "0.5mm"]


def test_resuming_a_finished_run_says_so_and_runs_nothing(tmp_path, capsys):
    out = tmp_path / "run"
    assert main(["cut", *TINY, "--out", str(out)]) == 0
    stamp = (out / "summary.json").stat().st_mtime_ns
    capsys.readouterr()
    assert main(["cut", "--resume", str(out)]) == 0
    assert capsys.readouterr().out == f"smsdem: the run in {out} is already complete; nothing to resume\n"
    assert (out / "summary.json").stat().st_mtime_ns == stamp
    # --resume writes into its folder: another --out is refused, not ignored; the same one is fine.
    with pytest.raises(SystemExit, match=rf"^smsdem cut: --resume {out} goes on writing into {out}; give no --out"):
        main(["cut", "--resume", str(out), "--out", str(tmp_path / "elsewhere")])
    assert not (tmp_path / "elsewhere").exists()
    assert main(["cut", "--resume", str(out), "--out", str(out)]) == 0
    # Where it runs may change on resuming (the numbers do not depend on it), and how far it cuts; what it runs may not.
    assert main(["cut", "--resume", str(out), "--threads", "1", "--backend", "cpu"]) == 0
    with pytest.raises(SystemExit, match=r"^smsdem cut: --resume DIR goes on with the case run into DIR; give no other "
                                         r"case options than where it runs \(--threads, --backend\) and a longer --distance$"):
        main(["cut", "--resume", str(out), "--seed", "2"])
    # A case file names the case: the same one is complete, another is refused, not resumed as the old.
    case = json.loads((out / "case.json").read_text())
    toml = tmp_path / "case.toml"
    toml.write_text("".join(f"{k} = {json.dumps(v)}\n" for k, v in case.items() if v is not None))
    assert main(["run", str(toml), "--resume", "--out", str(out)]) == 0
    assert "already complete" in capsys.readouterr().out
    ran = toml.read_text()
    toml.write_text(ran.replace("distance = 0.0005", "distance = 0.001").replace("seed = 1", "seed = 2"))
    with pytest.raises(SystemExit, match=rf"^smsdem run: resume: {out} holds a run of another case \(distance 0\.0005 "
                                         r"there, 0\.001 here; seed 1 there, 2 here\); go on with it as it was"):
        main(["run", str(toml), "--resume", "--out", str(out)])
    toml.write_text(ran.replace("distance = 0.0005", "distance = 0.0002"))
    with pytest.raises(SystemExit, match=rf"^smsdem run: resume: {out} was run to cut 0\.0005 m; a run goes on from there "
                                         r"to that distance or further, not back to 0\.0002 m"):
        main(["run", str(toml), "--resume", "--out", str(out)])
    assert (out / "summary.json").stat().st_mtime_ns == stamp


def test_the_same_command_begins_again_a_run_killed_in_its_packing(tmp_path):
    out = tmp_path / "run"

    def killed_in_its_packing():  # all a SIGKILL there leaves: the run's claim on the folder
        for f in out.iterdir():
            if f.name != "case.json":
                shutil.rmtree(f) if f.is_dir() else f.unlink()

    assert main(["cut", *TINY, "--quiet", "--out", str(out)]) == 0
    killed_in_its_packing()
    assert main(["cut", *TINY, "--quiet", "--out", str(out)]) == 0
    killed_in_its_packing()
    with pytest.raises(SystemExit, match=r"holds an earlier run \(case\.json\); give another folder, go on with it"):
        main(["cut", *TINY, "--seed", "2", "--quiet", "--out", str(out)])


def test_resuming_without_a_checkpoint_says_the_run_starts_afresh(tmp_path, capsys):
    out = tmp_path / "run"
    out.mkdir()
    (out / "case.json").write_text(json.dumps({"scale": 0.05, "distance": 0.0005}))
    assert main(["cut", "--resume", str(out)]) == 0
    assert f"smsdem: no checkpoint in {out}: the run starts afresh" in capsys.readouterr().err
    assert not json.loads((out / "summary.json").read_text())["interrupted"]


def test_lab_curves_write_crack_counts_as_whole_numbers(tmp_path):
    out = tmp_path / "disk"
    assert main(["lab", "brazilian", "--diameter", "7mm", "--quiet", "--out", str(out)]) == 0
    header, *rows = (out / "curve.csv").read_text().splitlines()
    assert header == "closure_m,force_n_per_m,cracks_tensile,cracks_shear"
    for row in rows:
        tensile, shear = row.split(",")[2:]
        assert tensile.isdigit() and shear.isdigit(), row


def test_a_cut_stopped_by_ctrl_c_exits_130_and_says_how_to_go_on(tmp_path, capsys, monkeypatch):
    import smsdem as sd

    step, calls = sd.Simulation.step, {"n": 0}

    def interrupted_step(self, n=1):
        calls["n"] += 1
        if calls["n"] == 40:
            raise KeyboardInterrupt
        step(self, n)

    monkeypatch.setattr(sd.Simulation, "step", interrupted_step)
    out = tmp_path / "run"
    assert main(["cut", "--scale", "0.05", "--distance", "2mm", "--dry", "--out", str(out)]) == 130
    assert f"(interrupted: the records so far are saved; `smsdem cut --resume {out}` goes on from the last checkpoint)" \
        in capsys.readouterr().out
    assert json.loads((out / "summary.json").read_text())["interrupted"]


@pytest.mark.parametrize("argv, command", [(["cut", "--rok", "white"], "smsdem cut"),
                                           (["lab", "ucs", "--out", "x", "--widht", "2"], "smsdem lab ucs")])
def test_an_unknown_option_gets_its_command_s_usage(argv, command, capsys):
    with pytest.raises(SystemExit) as e:
        main(argv)
    err = capsys.readouterr().err
    assert e.value.code == 2 and err.startswith(f"usage: {command} [-h] [--rock ROCK]")
    assert err.endswith(f"{command}: error: unrecognized arguments: {' '.join(argv[-2:])}\n")


def test_a_sweep_file_s_along_is_refused_naming_the_file_before_any_work(tmp_path):
    cases = tmp_path / "cases.toml"
    cases.write_text('along = "deph"\n[base]\nscale = 0.05\n[product]\npressure = [0, 1e6]\n')
    with pytest.raises(SystemExit, match=rf"^smsdem sweep: {cases}: along: one of pressure, depth, .* got 'deph'$"):
        main(["sweep", str(cases), "--out", str(tmp_path / "out")])
    assert not (tmp_path / "out").exists()


def test_a_ctrl_c_in_the_packing_and_a_failed_write_end_in_one_line(tmp_path, monkeypatch, capsys):
    def interrupted(*args, **kw):
        raise KeyboardInterrupt

    monkeypatch.setattr("smsdem.specimen.Specimen.pack", interrupted)
    assert main(["cut", "--scale", "0.05", "--quiet", "--out", str(tmp_path / "a")]) == 130
    assert capsys.readouterr().err == "smsdem cut: stopped; nothing more was saved\n"
    assert not (tmp_path / "a").exists(), "the run never began: no folder claims it"

    def full_disk(*args, **kw):
        raise OSError(28, "No space left on device", str(tmp_path / "b" / "result.npz"))

    monkeypatch.setattr("smsdem.specimen.Specimen.pack", full_disk)
    with pytest.raises(SystemExit, match=rf"^smsdem cut: {tmp_path / 'b' / 'result.npz'}: No space left on device$"):
        main(["cut", "--scale", "0.05", "--quiet", "--out", str(tmp_path / "b")])
