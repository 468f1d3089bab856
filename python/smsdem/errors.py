"""Exceptions smsdem raises besides ValueError (bad input, raised before any work starts), and how
its warnings are shown on a command's terminal."""

import signal
import sys


class DivergenceError(RuntimeError):
    """A run became non-physical and was stopped; everything recorded up to then is kept.

    Attributes
    ----------
    step : int
        The step in which it happened (0 is the first step).
    time : float
        Simulated time of that step, s.
    particle : int
        Index of the first particle found in a non-physical state.
    result : smsdem.Result or None
        For a cut, what was recorded up to the divergence.
    checkpoint : pathlib.Path or None
        For a case run into a folder, its last checkpoint: the state from before the bad step
        (Simulation.load_checkpoint reads it).
    """

    def __init__(self, message: str, step: int, time: float, particle: int):
        super().__init__(message)
        self.step = int(step)
        self.time = float(time)
        self.particle = int(particle)
        self.result = None
        self.checkpoint = None

    def __reduce__(self):
        # Sent back from a sweep's worker process: the exception's own arguments are the message
        # alone, so the default pickle could not rebuild it, and the pool took the worker for dead.
        # The result stays behind (its folder holds it); the checkpoint's path and the notes (a
        # save that failed) come along.
        notes = getattr(self, "__notes__", None)
        return _rebuilt_divergence, (str(self), self.step, self.time, self.particle, self.checkpoint, notes)


def _rebuilt_divergence(message: str, step: int, time: float, particle: int, checkpoint, notes=None) -> DivergenceError:
    error = DivergenceError(message, step, time, particle)
    error.checkpoint = checkpoint
    for note in notes or ():
        error.add_note(note)
    return error


def show_warning(message, category, filename, lineno, file=None, line=None) -> None:
    """A warning as one line of smsdem's, for `warnings.showwarning` (Python's default adds the
    source line that warned, which tells a user of the command nothing)."""
    print(f"smsdem: {message}", file=sys.stderr if file is None else file)


class Terminated(KeyboardInterrupt):
    """A SIGTERM (a batch scheduler's polite kill), taken as a Ctrl-C: the run stops and saves."""


def stop_as_ctrl_c(signum, frame):
    """SIGTERM's handler: stop the run as Ctrl-C does, so that it saves what it recorded (the
    default would end the process with nothing since the last checkpoint). A second SIGTERM,
    which a sweep forwards to workers that may have had theirs, is ignored: it would stop the save."""
    signal.signal(signum, signal.SIG_IGN)
    raise Terminated(f"signal {signum}")
