"""The cutting case end to end and what it reports: force peaks, specific energy, fragments,
the result folder, and a clean stop on Ctrl-C (physics.md sections 4-5)."""

import json
import math
import re
import warnings

import numpy as np
import pytest

import smsdem as sd
from smsdem import analysis
from conftest import assert_plain


@pytest.fixture(scope="module")
def block():
    return sd.Specimen.rectangle(0.024, 0.01, sd.BLACK, seed=3)


@pytest.fixture(scope="module")
def cut(block):
    sim = sd.Simulation(block, sd.Cutter.wedge(depth=0.002), snapshot_interval=1e-3)
    result = sim.run(distance=0.004)
    return sim, result


def test_a_cut_resists_the_tool_breaks_bonds_and_balances_its_energy(cut, block):
    sim, r = cut
    s = r.summary()
    assert_plain(s)
    assert s["mean_force_n_per_m"] > 0, "the rock must resist the tool's advance"
    # The rake face leans back and the chip rides up it: the rock pushes the tool up (Fy < 0).
    assert r.mean_thrust > 0 and r.mean_thrust == -s["mean_normal_force_n_per_m"]
    assert s["cracks_tensile"] + s["cracks_shear"] > 0
    # The crack evolution: by the last record, every crack the summary counts, by mode.
    counts = r.crack_counts()
    assert (counts["tensile"][-1], counts["shear"][-1]) == (s["cracks_tensile"], s["cracks_shear"])
    assert np.all(np.diff(counts["total"]) >= 0)
    assert s["cut_distance_m"] == pytest.approx(0.004, rel=1e-3)
    e = r.run["energy_j_per_m"]
    # Closed as the core's own cut closes it (rust/core/tests/conservation.rs): 1.9e-4 measured here.
    assert e["boundary_work"] > 0 and abs(e["balance"]) < 1e-3 * e["boundary_work"], e
    # The tool moves along x alone, so its work is the integral of Fx over its advance; each record
    # is its force's mean over the record's stretch of cut, so the sum of Fx times each stretch is
    # that integral (to the steps' discretisation, about 1e-4 here). The core's ledger sums the
    # cutter's F.v dt step by step: the records must give the same work, and SE is that work per
    # removed area.
    assert e["boundary_work"] == pytest.approx(s["tool_work_j_per_m"], rel=1e-3)
    assert s["specific_energy_j_per_m3"] == pytest.approx(e["boundary_work"] / r.removed_area, rel=1e-3)
    # The groove the 2 mm deep tool swept, from the block's face (its tip starts one largest radius
    # clear of it): what a cutting head's specific energy divides by.
    groove = 0.002 * (s["cut_distance_m"] - block.rock.r_max)
    assert s["specific_energy_groove_j_per_m3"] == pytest.approx(e["boundary_work"] / groove, rel=1e-3)
    # Where that work went: a dry cut's pore water takes none, each dissipation a share of its own.
    shares = s["tool_work_shares"]
    assert shares == analysis.work_shares(e) and shares["pore_water"] == 0.0
    assert min(shares["damping"], shares["friction"], shares["bond_break"]) > 0
    assert s["backend"] == "none" and s["particles"] == len(sim)
    assert s["case"]["fluid"] is None and s["case"]["porosity"] == block.porosity
    # The largest engaged force bounds every peak and the mean.
    assert s["max_force_n_per_m"] >= max(r.tool_force[r.peaks, 0].max(), s["mean_force_n_per_m"])


def test_a_result_prints_as_its_numbers_not_its_arrays(cut):
    _, r = cut
    text = repr(r)
    assert text.startswith(f"<Result: black at 0 MPa, 4.0 mm of cut, {len(r.radii)} particles, mean force ")
    assert f"{r.mean_force / 1e3:.2f} kN/m, {len(r.cracks)} cracks" in text and len(text) < 200


def test_fixed_particles_are_the_right_and_bottom_edges(cut, block):
    _, r = cut
    x = block.positions
    layer = 2 * block.rock.r_max
    expected = (x[:, 0] > block.outline[:, 0].max() - layer) | (x[:, 1] < layer)
    assert np.array_equal(r.fixed, expected)
    assert np.array_equal(r.snapshots[-1].positions[r.fixed], x[r.fixed]), "fixed particles never move"


def test_snapshots_follow_the_cut(cut):
    _, r = cut
    times = [s.time for s in r.snapshots]
    assert times == sorted(times) and len(times) >= 3
    assert r.snapshots[0].distance == 0.0  # after settling, before the cut
    assert r.snapshots[-1].distance == pytest.approx(r.cut_distance)
    # The tip is the wedge's lowest point, one cutting depth under the block's top, moving with the cut.
    s0, s1 = r.snapshots[0], r.snapshots[-1]
    assert all(np.array_equal(s.tip, s.cutter[np.argmin(s.cutter[:, 1])]) for s in r.snapshots)
    assert s1.tip == pytest.approx(s0.tip + [r.cut_distance, 0.0], abs=1e-12)
    # Picked by the cut's distance or time: the nearest snapshot.
    k = len(r.snapshots) // 2
    near = r.snapshots[k].distance + 0.2 * (r.snapshots[k + 1].distance - r.snapshots[k].distance)
    assert r.snapshot_index(distance=near) == k == r.snapshot_index(time=r.snapshots[k].time)
    assert r.snapshot_index(distance=1.0) == len(r.snapshots) - 1 and r.snapshot_index(time=0.0) == 0
    for both in ({}, {"distance": 0.001, "time": 0.001}):
        with pytest.raises(ValueError, match=r"^snapshot_index: give distance \(m\) or time \(s\)$"):
            r.snapshot_index(**both)
    with pytest.raises(ValueError, match=r"^distance: "):
        r.snapshot_index(distance=float("nan"))


def test_a_cut_ending_a_step_after_a_scheduled_snapshot_ends_with_one_frame_not_two(block):
    cutter = sd.Cutter.wedge(depth=0.002)
    dt = sd.Simulation(block, cutter).dt
    # 2,000.3 steps: the schedule rounds them to 2,000, the cut's distance up to 2,001.
    interval = 2000.3 * dt
    sim = sd.Simulation(block, cutter, snapshot_interval=interval)
    r = sim.run(distance=interval * cutter.speed)
    times = [s.time for s in r.snapshots]
    assert len(times) == 2 and times[-1] == sim.time, "the settled state, then the end"
    assert times[1] - times[0] == pytest.approx(2001 * dt, rel=1e-9)


def test_the_main_body_and_chips_partition_the_particles(cut):
    _, r = cut
    f = r.fragments()
    total = np.pi * (r.radii**2).sum()
    assert f["main_body_area"] + f["area"].sum() == pytest.approx(total)
    assert r.removed_area == pytest.approx(f["area"].sum())
    # Each chip's displacement since the settled state, from the snapshots; those that moved under
    # half a mean grain radius were cracked free where they lie.
    start, end = r.snapshots[0].positions, r.snapshots[-1].positions
    for label, moved in zip(f["label"], f["displacement"]):
        on = r.snapshots[-1].fragment == label
        assert moved == pytest.approx(np.average(np.hypot(*(end[on] - start[on]).T), weights=r.radii[on] ** 2))
    # The main body moves far less than the threshold of in place: what it measures is the chips'.
    body = ~r.on_chips()
    assert np.hypot(*(end[body] - start[body]).T).max() < 0.01 * analysis.IN_PLACE_RADII * r.radii.mean()
    assert 0 < f["in_place"].sum() < len(f["label"]), "the tool pushes some chips off, and leaves cracked ones in place"
    s = r.summary()
    assert s["fragments_in_place"] == f["in_place"].sum()
    assert s["fragment_area_in_place_m2"] == pytest.approx(f["area"][f["in_place"]].sum())
    assert np.array_equal(r.on_chips(), np.isin(r.snapshots[-1].fragment, f["label"]))


def test_a_result_folder_round_trips(cut, tmp_path):
    _, r = cut
    out = r.save(tmp_path / "run")
    for name in ("summary.json", "force_history.csv", "cracks.csv", "fragments.csv", "snapshots.pvd",
                 "figures/force_history.png", "figures/chips.png"):
        assert (out / name).is_file(), name
    assert len(list((out / "snapshots").glob("particles_*.vtp"))) == len(r.snapshots)
    header = (out / "fragments.csv").read_text().splitlines()[0]
    assert header == "label,particles,area_m2,centroid_x_m,centroid_y_m,displacement_m,in_place"
    assert repr(r.snapshots[-1]).startswith("<Snapshot at ") and len(repr(r.snapshots[-1])) < 120, "not its arrays"
    back = sd.Result.load(out)
    assert back.summary() == json.loads((out / "summary.json").read_text())
    # The rock as run, all of it, read back from the file: a preset's micro parameters and lab values.
    rock = sd.Rock.from_dict(json.loads((out / "summary.json").read_text())["case"]["rock_parameters"])
    assert rock == sd.BLACK and rock.bond == sd.BLACK.bond and rock.macro == sd.BLACK.macro
    assert back.case["seed"] == 3, "the packing's"
    assert back.summary() == r.summary()
    for name in ("time", "distance", "tool_force", "cracks", "radii", "fixed", "bond_pairs"):
        assert np.array_equal(getattr(back, name), getattr(r, name)), name
    for a, b in zip(back.snapshots, r.snapshots):
        assert a.time == b.time and np.array_equal(a.positions, b.positions) and np.array_equal(a.fragment, b.fragment)
    # `==` on records of arrays is identity, not numpy's ambiguous truth value: compare the arrays.
    assert r == r and back != r and back.snapshots[0] != r.snapshots[0] and r.snapshots[0] == r.snapshots[0]
    # ParaView's per-particle chip flag: the particles of fragments.csv's chips, no others.
    from smsdem import vtk

    _, _, last = vtk.read_particles(out / "snapshots" / f"particles_{len(r.snapshots) - 1:04d}.vtp")
    assert set(np.unique(last["fragment"][last["chip"]])) == set(r.fragments()["label"].tolist())
    # Each frame's files: its time and cut as FieldData, the intact bonds alone (by their index),
    # and the cracks so far with their bonds' normals.
    end, frame = r.snapshots[-1], len(r.snapshots) - 1
    for kind in ("particles", "bonds", "cracks", "cutter"):
        field = vtk.read_polydata(out / "snapshots" / f"{kind}_{frame:04d}.vtp")["field_data"]
        assert {k: a.tolist() for k, a in field.items()} == {"TimeValue": [end.time], "distance_m": [end.distance]}, kind
    bonds = vtk.read_polydata(out / "snapshots" / f"bonds_{frame:04d}.vtp")
    assert np.array_equal(bonds["cell_data"]["bond"], np.flatnonzero(end.bond_intact))
    assert np.array_equal(bonds["Lines"][0].reshape(-1, 2), r.bond_pairs[end.bond_intact])
    cracks = vtk.read_polydata(out / "snapshots" / f"cracks_{frame:04d}.vtp")["point_data"]
    assert np.array_equal(cracks["normal"][:, :2], np.column_stack([r.cracks["nx"], r.cracks["ny"]]))
    assert np.array_equal(cracks["time_s"], r.cracks["time"])
    header = (out / "force_history.csv").read_text().splitlines()[0]
    assert header == "time_s,distance_m,fx_n_per_m,fy_n_per_m,engaged,peak"
    # The records before the tool touches the rock read 0, not the negated empty sum's -0.0.
    assert r.tool_force[0, 0] == 0 and ",-0.0," not in (out / "force_history.csv").read_text()
    # The tables in memory are the files' columns, numbers included (as a DataFrame would read them).
    for name, columns in r.tables().items():
        written = np.genfromtxt(out / f"{name}.csv", delimiter=",", names=True, ndmin=1, dtype=None, encoding="utf-8")
        assert list(written.dtype.names) == list(columns), name
        for column, values in columns.items():
            assert np.array_equal(written[column], values), (name, column)
    assert r.tables()["force_history"]["peak"].sum() == len(r.peaks)


def test_a_result_saved_over_an_earlier_one_leaves_none_of_its_files(cut, tmp_path):
    _, result = cut  # dry: no pore-pressure figures
    later = len(result.snapshots)
    for stale in ("figures/pore_pressure.png", "figures/boundary.png", f"snapshots/particles_{later:04d}.vtp",
                  f"snapshots/cutter_{later + 5:04d}.vtp"):
        (tmp_path / stale).parent.mkdir(exist_ok=True)
        (tmp_path / stale).write_text("an earlier, wet and longer run's")
    result.save(tmp_path)
    assert not any((tmp_path / "figures" / f).exists() for f in ("pore_pressure.png", "boundary.png"))
    numbered = {int(p.stem[-4:]) for p in (tmp_path / "snapshots").glob("*.vtp")}
    assert numbered == set(range(later))
    # Saved without figures and snapshots, it removes those of the result saved before; what a
    # person put there stays.
    (tmp_path / "figures" / "my_notes.png").write_text("a person's own")
    result.save(tmp_path, figures=False, snapshots=False)
    assert [p.name for p in (tmp_path / "figures").iterdir()] == ["my_notes.png"]
    assert not list((tmp_path / "snapshots").glob("*.vtp")) and not (tmp_path / "snapshots.pvd").exists()


def test_ctrl_c_stops_cleanly_and_keeps_the_records(block, monkeypatch):
    sim = sd.Simulation(block, sd.Cutter.wedge(depth=0.002), settle=0.0)
    calls = {"n": 0}
    step = sim.step

    def interrupted_step(n=1):
        calls["n"] += 1
        if calls["n"] == 100:
            raise KeyboardInterrupt
        step(n)

    monkeypatch.setattr(sim, "step", interrupted_step)
    r = sim.run(distance=0.003)
    assert r.run["interrupted"] is True
    assert 0 < r.cut_distance < 0.003
    assert len(r.time) > 0 and r.snapshots[-1].time == sim.time
    # Resumed, the bar counts the whole cut and starts where the first run stopped.
    bars = []
    monkeypatch.setattr(sd.cutting, "cut_bar", lambda total, done, progress: bars.append((total, done)))
    sim.resume(progress=True)
    step_mm = sim.dt * 1.0 * 1e3  # the cut's length is a whole number of steps at 1 m/s
    assert bars == [(pytest.approx(3.0, abs=step_mm), pytest.approx(r.cut_distance * 1e3))]  # mm


def test_bad_cutting_input_is_refused_before_any_work(block):
    with pytest.raises(ValueError, match="cutter.depth"):
        sd.Cutter.wedge(depth=-0.01)
    with pytest.raises(ValueError, match="cutter.inclination"):
        sd.Cutter.wedge(inclination=95)
    with pytest.raises(ValueError, match=r"^cutter\.tip_angle: 1\.0472 degrees is thinner .* not radians"):
        sd.Cutter.wedge(tip_angle=np.radians(60), inclination=np.radians(45))
    with pytest.raises(ValueError, match=r"^cutter\.inclination, cutter\.tip_angle: the clearance face would dip 10\.0 "
                                         r"degrees below the cut floor, .* at least half the tip angle \(30 degrees\)"):
        sd.Cutter.wedge(tip_angle=60, inclination=20)
    assert sd.Cutter.wedge().clearance_angle == 15.0 and sd.Cutter.wedge(tip_angle=60, inclination=30).clearance_angle == 0.0
    with pytest.raises(ValueError, match="cutter.depth: .* more than half"):
        sd.Simulation(block, sd.Cutter.wedge(depth=0.008))
    with pytest.raises(ValueError, match='backend: "auto", "cpu" or "gpu", got \'cuda\''):
        sd.Simulation(block, sd.Cutter.wedge(depth=0.002), backend="cuda")
    sim = sd.Simulation(block, sd.Cutter.wedge(depth=0.002))
    with pytest.raises(ValueError, match="fixed right edge"):
        sim.run(distance=0.05)
    with pytest.raises(ValueError, match="not both"):
        sim.run(distance=0.001, duration=1e-3)
    assert sim.steps == 0


def test_a_cut_of_tens_of_millions_of_steps_is_told_its_length_before_it_starts(block, monkeypatch):
    # 3 mm at 1 mm/s (a speed meant in m/s typed in mm/s): a thousand times the steps at 1 m/s.
    sim = sd.Simulation(block, sd.Cutter.wedge(depth=0.002, speed=1e-3), settle=0.0)
    monkeypatch.setattr(sim, "step", lambda n=1: (_ for _ in ()).throw(KeyboardInterrupt))
    steps = 3.0 / sim.dt
    assert steps > sd.cutting.LONG_CUT_STEPS
    told = f"run: this cut is {steps:.3g} steps of {sim.dt:.3g} s (3 s of cutting at 0.001 m/s), over ten times"
    with pytest.warns(RuntimeWarning, match="^" + re.escape(told)):
        sim.run(distance=0.003, progress=False)
    fast = sd.Simulation(block, sd.Cutter.wedge(depth=0.002), settle=0.0)
    monkeypatch.setattr(fast, "step", lambda n=1: (_ for _ in ()).throw(KeyboardInterrupt))
    with warnings.catch_warnings():
        warnings.filterwarnings("error", message="run: this cut")
        fast.run(distance=0.003, progress=False)


def test_a_long_settling_counts_towards_the_long_run_warning(block, monkeypatch):
    # settle=2 (seconds meant as milliseconds): some 20 million steps before the tool moves.
    sim = sd.Simulation(block, sd.Cutter.wedge(depth=0.002), settle=2.0)
    monkeypatch.setattr(sim, "step", lambda n=1: (_ for _ in ()).throw(KeyboardInterrupt))
    settling = math.ceil(2.0 / sim.dt - 1e-9)
    assert settling > sd.cutting.LONG_CUT_STEPS
    with pytest.warns(RuntimeWarning, match=re.escape(f"m/s, after {settling:.3g} steps of settling), over ten times")):
        sim.run(distance=0.001, progress=False)


@pytest.mark.parametrize("keyword, value, said", [
    ("snapshot_interval", 1e-9, "snapshot_interval: 1e-09 s is shorter than the time step"),
    ("record_spacing", 1e-9, "record_spacing: 1e-09 m is less than the tool's advance in one time step"),
])
def test_a_snapshot_or_record_interval_under_one_step_is_refused(block, keyword, value, said):
    with pytest.raises(ValueError, match="^" + re.escape(said)):
        sd.Simulation(block, sd.Cutter.wedge(depth=0.002), **{keyword: value})


def test_the_paper_wedge_has_a_15_degree_rake():
    c = sd.Cutter.wedge()
    assert c.rake_angle == pytest.approx(15.0)
    tip, rake_end, _ = c.polygon([0.0, 0.0])
    assert np.degrees(np.arctan2(-rake_end[0], rake_end[1])) == pytest.approx(15.0)


def test_loading_a_folder_that_is_not_a_result_says_so(tmp_path):
    with pytest.raises(FileNotFoundError, match="result.npz"):
        sd.Result.load(tmp_path)


def test_a_wet_cut_gives_the_same_numbers_on_one_thread_or_two(block):
    runs = []
    for threads in (1, 2):
        sim = sd.Simulation(block, sd.Cutter.wedge(depth=0.002), fluid=sd.SEAWATER, ambient_pressure=20e6, threads=threads)
        runs.append(sim.run(distance=0.002))
    one, two = runs
    # The summary states the water the pressures followed, in SI with units in the keys.
    fluid = one.summary()["case"]["fluid"]
    assert fluid == sd.SEAWATER.description() and fluid["permeability_m2"] == sd.SEAWATER.permeability
    assert fluid["diffusivity_m2_per_s"] == pytest.approx(2e9 * 1e-15 / 1e-3)
    assert np.array_equal(one.tool_force, two.tool_force)
    assert np.array_equal(one.cracks, two.cracks)
    assert np.array_equal(one.snapshots[-1].pore_pressure, two.snapshots[-1].pore_pressure)


def test_a_diverged_cut_raises_with_its_records_and_the_case_saves_them(monkeypatch, tmp_path):
    from smsdem.case import Case
    from smsdem.simulation import Simulation

    real_step = Simulation.step
    calls = {"n": 0}

    def diverging_step(self, n=1):
        calls["n"] += self._case is not None  # the packing steps simulations of its own
        if calls["n"] == 4:
            raise sd.DivergenceError("particle 7 left the domain", step=self.steps, time=self.time, particle=7)
        real_step(self, n)

    monkeypatch.setattr(Simulation, "step", diverging_step)
    case = Case(scale=0.1, distance=0.003, dry=True)
    with pytest.raises(sd.DivergenceError) as e:
        case.run(tmp_path / "run", progress=False)
    assert e.value.result.run["error"] == "particle 7 left the domain"
    saved = json.loads((tmp_path / "run" / "summary.json").read_text())
    assert saved["error"] == "particle 7 left the domain" and saved["steps"] > 0
    # The folder's checkpoint is a state from before the bad step, and it loads.
    assert e.value.checkpoint == tmp_path / "run" / "checkpoint.npz"
    before = sd.Simulation.load_checkpoint(e.value.checkpoint)
    assert 0 < before.steps < saved["steps"]


def test_a_divergence_whose_records_cannot_be_saved_is_still_the_divergence(monkeypatch, tmp_path):
    from smsdem import io
    from smsdem.case import Case
    from smsdem.simulation import Simulation

    real_step = Simulation.step

    def diverging_step(self, n=1):
        if self._case is not None and self.steps > 0:  # past the packing's own simulations
            raise sd.DivergenceError("particle 7 left the domain", step=self.steps, time=self.time, particle=7)
        real_step(self, n)

    def full_disk(result, out, **kw):
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(Simulation, "step", diverging_step)
    monkeypatch.setattr(io, "save", full_disk)
    with pytest.raises(sd.DivergenceError, match="particle 7 left the domain") as e:
        Case(scale=0.05, distance=0.001, dry=True).run(tmp_path / "run", progress=False)
    (note,) = e.value.__notes__
    assert note.startswith(f"its records could not be saved into {tmp_path / 'run'} (OSError: ")
    assert "No space left on device" in note
    # The flush at the cut's start wrote a checkpoint (only io.save fails): the note names it.
    assert e.value.checkpoint == tmp_path / "run" / "checkpoint.npz" and note.endswith(
        f"; {e.value.checkpoint} holds the state from before it")
    assert e.value.result.run["error"] == "particle 7 left the domain"  # in memory, to save elsewhere


def test_a_folder_flushed_mid_run_holds_the_chips_of_its_cracks(monkeypatch, tmp_path):
    from smsdem.case import Case
    from smsdem.simulation import Simulation

    real_step = Simulation.step
    calls = {"n": 0}

    def killed_step(self, n=1):
        real_step(self, n)
        calls["n"] += self._case is not None  # the packing steps simulations of its own
        if calls["n"] == 700:  # 2 mm into a 3 mm cut, past the first cracks
            self._case.flush(self)  # as the periodic flush does, just before the process dies
            raise RuntimeError("killed")

    monkeypatch.setattr(Simulation, "step", killed_step)
    with pytest.raises(RuntimeError, match="killed"):
        Case(scale=0.1, distance=0.003, dry=True).run(tmp_path / "run", progress=False)
    partial = sd.Result.load(tmp_path / "run")
    broken = int((~partial.snapshots[-1].bond_intact).sum())
    assert partial.run["interrupted"] and broken == len(partial.cracks) > 0
    rows = (tmp_path / "run" / "fragments.csv").read_text().splitlines()
    assert len(rows) - 1 == len(partial.fragment_areas) > 0


def test_a_cut_continued_from_a_checkpoint_is_the_uninterrupted_cut(block, tmp_path):
    def new():
        return sd.Simulation(block, sd.Cutter.wedge(depth=0.002), fluid=sd.SEAWATER, ambient_pressure=10e6,
                             snapshot_interval=5e-4)

    straight = new()
    straight.run(distance=0.002)
    path = straight.save_checkpoint(tmp_path / "cut.ckpt.npz")
    whole = straight.run(distance=0.002)

    resumed = sd.Simulation.load_checkpoint(path)
    continued = resumed.run(distance=0.002)
    assert continued.summary() | {"wall_time_s": 0, "stage_times_s": 0} == whole.summary() | {"wall_time_s": 0, "stage_times_s": 0}
    for name in ("time", "tool_force", "cracks", "fixed"):
        assert np.array_equal(getattr(continued, name), getattr(whole, name)), name
    assert [s.time for s in continued.snapshots] == [s.time for s in whole.snapshots]
    assert np.array_equal(continued.snapshots[-1].pore_pressure, whole.snapshots[-1].pore_pressure)
    assert np.array_equal(resumed.positions, straight.positions)


def test_a_damaged_checkpoint_is_refused(block, tmp_path):
    sim = sd.Simulation(block, sd.Cutter.wedge(depth=0.002))
    path = sim.save_checkpoint(tmp_path / "a.npz")
    data = bytearray(path.read_bytes())
    (tmp_path / "half.npz").write_bytes(bytes(data[: len(data) // 2]))
    with pytest.raises(ValueError, match="not a readable smsdem checkpoint"):
        sd.Simulation.load_checkpoint(tmp_path / "half.npz")
    (tmp_path / "other.npz").write_bytes(b"hello")
    with pytest.raises(ValueError, match="not a readable smsdem checkpoint"):
        sd.Simulation.load_checkpoint(tmp_path / "other.npz")


def test_a_result_saved_into_another_run_s_folder_is_refused_or_replaces_that_run_whole(cut, tmp_path):
    _, result = cut
    (tmp_path / "case.json").write_text('{"pressure": 30e6}')  # another case's run, killed before its first save
    (tmp_path / "checkpoint.npz").write_text("that run's state")
    (tmp_path / "my_notes.txt").write_text("a person's own")
    with pytest.raises(ValueError, match=rf"^directory: {tmp_path} holds an earlier run \(case\.json, checkpoint\.npz\); "
                                         r"give another folder or overwrite=True to replace it$"):
        result.save(tmp_path, figures=False)
    assert (tmp_path / "case.json").read_text() == '{"pressure": 30e6}', "refused before anything is written"
    result.save(tmp_path, figures=False, overwrite=True)
    assert not (tmp_path / "case.json").exists() and not (tmp_path / "checkpoint.npz").exists()
    assert (tmp_path / "my_notes.txt").exists() and sd.Result.load(tmp_path).summary() == result.summary()
    # The same result saved again: nothing to replace, no warning; a folder's case.json beside it
    # stays, also where an earlier smsdem derived other numbers from the same records.
    (tmp_path / "case.json").write_text('{"pressure": 0}')
    summary = json.loads((tmp_path / "summary.json").read_text())
    (tmp_path / "summary.json").write_text(json.dumps({**summary, "warnings": [], "mean_force_n_per_m": 1.0}))
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        result.save(tmp_path, figures=False)
    assert (tmp_path / "case.json").exists()


def test_progress_written_to_a_log_file_is_lines_not_one_line_of_carriage_returns(capsys, monkeypatch):
    from smsdem import progress

    monkeypatch.setattr(progress, "LOG_EVERY", 0.0)  # every redraw, so that each is seen
    bar = progress.cut_bar(total=2.0, done=0.0, progress=True)
    for _ in range(2):
        bar.update(1.0)
    bar.close()
    line = progress.StatusLine()
    line.show("strain 1e-3")
    line.show("strain 2e-3")
    line.end()
    out, err = capsys.readouterr()
    assert "\r" not in err and [row[:18] for row in err.splitlines()][-3] == "cut 2.00/2.00 mm |"
    assert err.endswith("\nstrain 1e-3\nstrain 2e-3\n") and out == "", "progress on stderr, as the bar's"


def test_a_cut_too_short_to_engage_is_said_before_it_runs_and_once(monkeypatch):
    from smsdem import cutting
    from smsdem.case import Case

    case = Case(scale=0.05, distance=0.0005, dry=True, threads=1)
    # Stopped (as by Ctrl-C) as the cut starts: what was said came before the cut, not from its end.
    monkeypatch.setattr(cutting.CuttingCase, "_cut", lambda self, sim, steps, progress: (_ for _ in ()).throw(KeyboardInterrupt))
    with pytest.warns(RuntimeWarning, match=r"^no forces to average: the cut engages .* this run cuts 0\.50 mm; cut further$"):
        stopped = case.run(progress=False)
    assert stopped.run["interrupted"] and not any(w.startswith("no forces") for w in stopped.warnings())
    monkeypatch.undo()
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")  # not Python's once per place, which a filter set anywhere resets
        done = case.run(progress=False)
    said = [str(w.message) for w in caught if str(w.message).startswith("no forces to average")]
    assert said == done.warnings()[:1], "said before, not again after"
