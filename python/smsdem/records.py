"""Record layouts of the state and logs a Simulation hands out (structured numpy arrays), and
the read-only copies they come in."""

from __future__ import annotations

import numpy as np

BOND_DTYPE = np.dtype(
    [("i", np.int64), ("j", np.int64), ("intact", np.bool_),
     ("normal_force", np.float64), ("shear_force", np.float64), ("moment", np.float64)]
)
CONTACT_DTYPE = np.dtype([("i", np.int64), ("j", np.int64), ("normal_force", np.float64), ("shear_force", np.float64)])
CRACK_DTYPE = np.dtype(
    [("time", np.float64), ("step", np.int64), ("x", np.float64), ("y", np.float64), ("mode", "U7"),
     ("i", np.int64), ("j", np.int64), ("nx", np.float64), ("ny", np.float64)]
)
WALL_HISTORY_DTYPE = np.dtype(
    [("time", np.float64), ("dx", np.float64), ("dy", np.float64), ("fx", np.float64), ("fy", np.float64)]
)


def crack_columns(cracks: np.ndarray) -> dict[str, np.ndarray]:
    """A crack log (CRACK_DTYPE) as the columns of a cracks.csv, named with their units."""
    c = cracks
    return {"time_s": c["time"], "step": c["step"], "x_m": c["x"], "y_m": c["y"], "mode": c["mode"], "i": c["i"],
            "j": c["j"], "nx": c["nx"], "ny": c["ny"]}


def frozen(a: np.ndarray) -> np.ndarray:
    a.flags.writeable = False
    return a


def structured(dtype: np.dtype, columns: dict) -> np.ndarray:
    n = len(next(iter(columns.values())))
    out = np.empty(n, dtype=dtype)
    for name, values in columns.items():
        out[name] = values
    return frozen(out)
