"""smsdem: bonded-particle DEM of seafloor massive sulfide rock cut under water pressure.

A Rust core (PFC-style linear contacts and parallel bonds, rayon in parallel) driven from Python
with numpy arrays in SI units. See the README for the model's assumptions.
"""

from . import _core, analysis, backend, records, specimen, tools
from .errors import DivergenceError
from .cutting import Snapshot
from .materials import BLACK, PAPER_BLACK, PAPER_WHITE, SEAWATER, WHITE, LinearContact, ParallelBond, PoreFluid, Rock
from .result import Result
from .simulation import Simulation
from .tools import Cutter
from .wall import Wall
from .specimen import Specimen, hexagonal_lattice
from .case import Case
from .sweeps import sweep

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
