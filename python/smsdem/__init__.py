"""smsdem: bonded-particle DEM of seafloor massive sulfide rock cut under water pressure.

A Rust core (PFC-style linear contacts and parallel bonds, rayon in parallel) coupled two-way with
a smoothed-particle pore-pressure solver (CPU, or WGSL on a GPU), driven from Python with numpy
arrays in SI units (text with units is taken too: "20MPa", "3mm"). A cut in a few lines:

    import smsdem as sd
    result = sd.Case(rock="black", pressure="20MPa", scale=0.2).run("runs/cut")
    result.summary()["mean_peak_force_n_per_m"]     # N/m; the folder holds CSV, VTK and figures

Where to look: Case (a cutting run as the paper sets it up, its fields the CLI's options),
Simulation, Specimen and Cutter (any case of one's own), Result (forces, cracks, chips, specific
energy), smsdem.lab (UCS, Brazilian and biaxial tests), smsdem.calibrate (micro parameters for
lab targets), sweep (many cases on local processes or a Dask cluster; SweepResult.load reads a sweep's folder back), smsdem.theory (Nishimatsu,
Evans). The command line is `smsdem --help`; docs/physics.md has every equation, and the README
what the model gets right and where it departs from the paper.
"""

from . import _core, analysis, backend, records, specimen, tools
from .errors import DivergenceError
from .cutting import Snapshot
from .materials import BLACK, PAPER_BLACK, PAPER_WHITE, WHITE, LinearContact, ParallelBond, Rock
from .pore_fluid import SEAWATER, PoreFluid
from .result import Result
from .simulation import Simulation
from .tools import Cutter
from .wall import Wall
from .specimen import Specimen, hexagonal_lattice
from .case import Case
from .sweeps import SweepResult, sweep

__version__ = _core.CORE_VERSION

__all__ = [
    "BLACK",
    "Case",
    "Cutter",
    "DivergenceError",
    "LinearContact",
    "PAPER_BLACK",
    "PAPER_WHITE",
    "ParallelBond",
    "PoreFluid",
    "Result",
    "Rock",
    "SEAWATER",
    "Simulation",
    "Snapshot",
    "Specimen",
    "SweepResult",
    "WHITE",
    "Wall",
    "hexagonal_lattice",
    "sweep",
    "__version__",
]

#: Submodules imported on first use (`sd.lab.biaxial`, `sd.plot`), so that `import smsdem` does
#: not pay for matplotlib or scipy.
_LAZY = ("calibrate", "lab", "lab_figures", "paper", "plot", "strength", "theory", "vtk")


def __getattr__(name: str):
    if name in _LAZY:
        import importlib

        return importlib.import_module(f".{name}", __name__)
    raise AttributeError(f"module 'smsdem' has no attribute {name!r}")


def __dir__() -> list[str]:
    # The lazy modules too: a notebook's completion offers sd.lab and sd.plot before their import.
    return sorted({*globals(), *_LAZY})
