"""Damaged files give a clear error, never a crash or garbage: checkpoints and result folders
with bytes flipped, cut short or replaced (property-based, with hypothesis)."""

import shutil

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import smsdem as sd


@pytest.fixture(scope="module")
def saved(tmp_path_factory):
    """A checkpoint and a result folder of a short wet cut."""
    root = tmp_path_factory.mktemp("saved")
    block = sd.Specimen.rectangle(0.02, 0.008, sd.BLACK, seed=5)
    sim = sd.Simulation(block, sd.Cutter.wedge(depth=0.0015), fluid=sd.SEAWATER, ambient_pressure=10e6)
    result = sim.run(distance=0.001)
    sim.save_checkpoint(root / "sim.npz")
    result.save(root / "run", figures=False, snapshots=False)
    return root


def damage(data: bytes, cut: int | None, flips: list[tuple[int, int]]) -> bytes:
    out = bytearray(data if cut is None else data[: cut % max(len(data), 1)])
    for where, bits in flips:
        if out:
            out[where % len(out)] ^= bits
    return bytes(out)


DAMAGE = dict(cut=st.none() | st.integers(min_value=0), flips=st.lists(st.tuples(st.integers(min_value=0), st.integers(1, 255)), max_size=4))
SETTINGS = settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])


@SETTINGS
@given(**DAMAGE)
def test_a_damaged_checkpoint_loads_exactly_or_is_refused(saved, tmp_path, cut, flips):
    original = (saved / "sim.npz").read_bytes()
    bad = damage(original, cut, flips)
    path = tmp_path / "bad.npz"
    path.write_bytes(bad)
    try:
        sim = sd.Simulation.load_checkpoint(path)
    except ValueError:
        return
    # Loaded: then it is the saved state, bit for bit (a flip inside zip padding changes nothing).
    good = sd.Simulation.load_checkpoint(saved / "sim.npz")
    assert np.array_equal(sim.positions, good.positions) and np.array_equal(sim.pore_pressure, good.pore_pressure)


@SETTINGS
@given(**DAMAGE)
def test_a_damaged_result_folder_loads_or_is_refused(saved, tmp_path, cut, flips):
    folder = tmp_path / "run"
    shutil.rmtree(folder, ignore_errors=True)
    shutil.copytree(saved / "run", folder)
    (folder / "result.npz").write_bytes(damage((saved / "run" / "result.npz").read_bytes(), cut, flips))
    try:
        loaded = sd.Result.load(folder)
    except ValueError:
        return
    # Loaded: then it is the saved result (a flip inside zip padding changes nothing).
    good = sd.Result.load(saved / "run")
    assert loaded.summary() == good.summary()
    for name in ("time", "tool_force", "cracks", "positions", "bond_pairs"):
        assert np.array_equal(getattr(loaded, name), getattr(good, name)), name


@pytest.mark.parametrize("offset, bits", [(8, 0x01), (8, 0x40), (10, 0x01)],
                         ids=["marked encrypted", "marked strongly encrypted", "another compression method"])
@pytest.mark.parametrize("which", ["checkpoint", "result"])
def test_an_entry_header_damaged_into_one_zipfile_cannot_read_is_refused(saved, tmp_path, which, offset, bits):
    """A flipped bit in the central-directory record of an entry the loader reads (meta.npy), its
    flags or its compression method, makes zipfile raise RuntimeError or NotImplementedError rather
    than BadZipFile, as the property test above found."""
    import zipfile

    source = saved / "sim.npz" if which == "checkpoint" else saved / "run" / "result.npz"
    with zipfile.ZipFile(source) as archive:
        entries = archive.infolist()
    k = [e.filename for e in entries].index("meta.npy")
    bad = bytearray(source.read_bytes())
    end = bad.rfind(b"PK\x05\x06")  # the end record, which says where the central directory starts
    record = int.from_bytes(bad[end + 16:end + 20], "little")
    for _ in range(k):
        record = bad.index(b"PK\x01\x02", record + 4)
    bad[record + offset] ^= bits
    if which == "checkpoint":
        (tmp_path / "bad.npz").write_bytes(bytes(bad))
        with pytest.raises(ValueError, match="not a readable smsdem checkpoint"):
            sd.Simulation.load_checkpoint(tmp_path / "bad.npz")
    else:
        shutil.copytree(saved / "run", tmp_path / "run")
        (tmp_path / "run" / "result.npz").write_bytes(bytes(bad))
        with pytest.raises(ValueError, match="not a readable smsdem result"):
            sd.Result.load(tmp_path / "run")
