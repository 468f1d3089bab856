"""Checkpoints of a Simulation: the core's whole state (rust/core/src/checkpoint.rs) and what the
Python side holds besides (the laws, the soft flags, the walls, and for a cut its specimen, cutter,
schedule and snapshots), in one .npz file written atomically. A run continued from a checkpoint
gives bit-identical results to the run that was not interrupted."""

from __future__ import annotations

import json
from dataclasses import asdict
from pathlib import Path

import numpy as np

from . import _core
from . import backend as backends
from .io import read_snapshots, reading_npz, snapshot_arrays, write_npz
from .materials import LinearContact, ParallelBond, Rock
from .pore_fluid import PoreFluid

#: Bumped whenever the Python part of a checkpoint changes shape.
FORMAT = 1

_SPECIMEN_ARRAYS = ("positions", "radii", "soft", "bond_pairs", "outline")


def save(sim, path) -> Path:
    """Write `sim`'s whole state to `path` (an .npz file)."""
    from . import __version__

    path = Path(path)
    arrays = {"core": np.frombuffer(sim._engine.checkpoint(), dtype=np.uint8), "soft": sim.soft}
    meta = {
        "format": FORMAT, "smsdem": __version__, "walls": len(sim.walls),
        "contact": asdict(sim.contact), "bond": None if sim.bond is None else asdict(sim.bond),
        "fluid": None if sim.fluid is None else asdict(sim.fluid), "backend": sim._backend_request,
    }
    case = sim._case
    if case is not None:
        specimen = case.specimen
        arrays.update({f"specimen_{name}": getattr(specimen, name) for name in _SPECIMEN_ARRAYS})
        arrays.update(snapshot_arrays(case.snapshots))
        meta["case"] = {
            "rock": specimen.rock.to_dict(), "porosity": specimen.porosity, "locked_in_stress": specimen.locked_in_stress,
            "seed": specimen.seed,
            "cutter": asdict(case.cutter), "settle": case.settle, "record_spacing": case.record_spacing,
            "snapshot_interval": case.snapshot_interval, "ambient_pressure": case.description["ambient_pressure_pa"],
            "snapshots": len(case.snapshots), "wall_time": case.elapsed(),
            "settled_at": case.settled_at, "goal": case.goal,
        }
    arrays["meta"] = np.array(json.dumps(meta))
    write_npz(path, arrays)
    return path


def load(path, backend: str | None = None):
    """The Simulation saved in `path` by `save`, its fluid passes on `backend` ("auto", "cpu",
    "gpu"; default the one the saved simulation asked for). A file that is not a checkpoint, or a
    damaged one, raises ValueError saying which."""
    from .simulation import Simulation

    path = Path(path)
    with reading_npz(path, "smsdem checkpoint") as z:
        meta = json.loads(str(z["meta"]))
        if meta.get("format") != FORMAT:
            raise ValueError(f"checkpoint format {meta.get('format')!r}; this smsdem reads {FORMAT}")
        request = backends.check(meta.get("backend", "auto") if backend is None else backend)
        on_gpu = backends.resolve(request, wet=meta["fluid"] is not None)
        engine = _core.Engine.from_checkpoint(z["core"].tobytes())
        if on_gpu:
            engine.use_gpu()
        sim = Simulation.__new__(Simulation)
        sim._attach(
            engine, soft=z["soft"], contact=LinearContact(**meta["contact"]),
            bond=None if meta["bond"] is None else ParallelBond(**meta["bond"]),
            fluid=None if meta["fluid"] is None else PoreFluid(**meta["fluid"]), backend=request,
        )
        for _ in range(meta["walls"]):
            sim._register_wall()
        if "case" in meta:
            sim._case = _cutting_case(meta["case"], z, sim)
    return sim


def _cutting_case(meta: dict, z, sim):
    """The CuttingCase of a checkpoint: rebuilt from its specimen and cutter (which fix the cutter's
    start, the fixed particles and the reach), then given back its snapshots and schedule."""
    from .cutting import CuttingCase
    from .specimen import Specimen
    from .tools import Cutter

    rock = Rock.from_dict(meta["rock"])
    specimen = Specimen(rock=rock, porosity=meta["porosity"], locked_in_stress=meta["locked_in_stress"], seed=meta.get("seed"),
                        **{name: z[f"specimen_{name}"] for name in _SPECIMEN_ARRAYS})
    case = CuttingCase(specimen, Cutter(**meta["cutter"]), settle=meta["settle"], record_spacing=meta["record_spacing"],
                       snapshot_interval=meta["snapshot_interval"], ambient_pressure=meta["ambient_pressure"],
                       fluid=sim.fluid, damping=sim.damping)  # the engine's own, in its state
    case.tool = sim.walls[0]
    case.snapshots = read_snapshots(z, meta["snapshots"])
    case.wall_time, case.settled_at, case.goal = meta["wall_time"], meta["settled_at"], meta["goal"]
    return case
