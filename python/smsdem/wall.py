"""A rigid wall of a running simulation: its state, prescribed velocity and force history."""

from __future__ import annotations

import numpy as np

from . import _core
from . import _validate as check
from .records import WALL_HISTORY_DTYPE, frozen, structured


class Wall:
    """A rigid polygon wall of a simulation, moving with a prescribed velocity.

    Obtained from :meth:`Simulation.add_wall`. `force` is the force of the particles on the wall
    during the last step, N/m (its reaction on the particles is the opposite).
    """

    def __init__(self, engine: _core.Engine, index: int):
        self._engine = engine
        self.index = index

    def _state(self) -> dict:
        return self._engine.wall(self.index)

    @property
    def force(self) -> np.ndarray:
        """Force of the particles on the wall in the last step, (2,) N/m."""
        return frozen(np.array(self._state()["force"]))

    @property
    def velocity(self) -> np.ndarray:
        """Prescribed velocity, (2,) m/s; assign to change it between steps."""
        return frozen(np.array(self._state()["velocity"]))

    @velocity.setter
    def velocity(self, value) -> None:
        v = check.points("velocity", [value], 1)[0]
        self._engine.set_wall_velocity(self.index, (float(v[0]), float(v[1])))

    @property
    def vertices(self) -> np.ndarray:
        """Current vertices, (k, 2) m."""
        return frozen(self._state()["vertices"])

    @property
    def displacement(self) -> np.ndarray:
        """Displacement since creation, (2,) m."""
        return frozen(np.array(self._state()["displacement"]))

    @property
    def friction(self) -> float:
        """Coulomb friction coefficient of particle-wall contacts, dimensionless."""
        return self._state()["friction"]

    @property
    def history(self) -> np.ndarray:
        """Force history: one record per `record_interval` steps with fields time (s), dx, dy
        (displacement, m) and fx, fy (mean force on the wall over the interval, N/m)."""
        h = self._engine.wall_history(self.index)
        d, f = h["displacement"], h["force"]
        return structured(WALL_HISTORY_DTYPE, {"time": h["time"], "dx": d[:, 0], "dy": d[:, 1], "fx": f[:, 0], "fy": f[:, 1]})
