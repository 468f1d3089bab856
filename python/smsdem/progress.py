"""What a long run shows on the console: a bar of the cut (tqdm) and a lab test's status line.
On a terminal they are rewritten in place; in a log file or a batch job's output they are written
less often, so that a run of an hour leaves a log a person can read."""

from __future__ import annotations

import math
import sys
import time

#: Seconds between a progress line's writes where the output is not a terminal.
LOG_EVERY = 30.0


def _in_place(stream) -> bool:
    """Whether `stream` redraws a line in place: a terminal, or a Jupyter kernel's output (not a
    terminal, but it renders a carriage return); not a closed stream or a file."""
    try:
        return stream.isatty() or "ipykernel" in sys.modules
    except (AttributeError, ValueError):  # no isatty, or closed
        return False


def cut_bar(total: float, done: float, progress: bool):
    """A bar of the cut in mm: `total` mm, `done` of them already cut; None without `progress`."""
    if not progress:
        return None
    return _bar(total=round(total, 6), initial=round(done, 6), unit="mm", desc="cut",
                bar_format="{desc} {n:.2f}/{total:.2f} mm |{bar}| {elapsed}<{remaining} {postfix}")


def step_bar(steps: int):
    """A bar of `steps` time steps (Simulation.step with progress)."""
    return _bar(total=steps, unit="step", desc="smsdem")


def _bar(**kw):
    from tqdm import tqdm

    if _in_place(sys.stderr):
        return tqdm(dynamic_ncols=True, mininterval=1.0, **kw)
    # maxinterval too: tqdm's monitor thread redraws a slow bar every maxinterval (10 s) regardless.
    return tqdm(file=_Lines(sys.stderr), ncols=100, mininterval=LOG_EVERY, maxinterval=LOG_EVERY, **kw)


class _Lines:
    """A stream for a bar where stderr is not a terminal: each redraw a line of its own, where
    tqdm would rewrite one line with carriage returns into a single line of the whole run."""

    def __init__(self, stream):
        self.stream = stream

    def write(self, text: str) -> None:
        line = text.strip("\r\n")
        if line:
            self.stream.write(line + "\n")

    def flush(self) -> None:
        self.stream.flush()


class StatusLine:
    """A packing's or a test's progress on stderr, as the cut's bar is (stdout holds what a run
    gives): one line rewritten in place on a terminal; elsewhere (a log file, a batch job) a line
    of its own at most every LOG_EVERY seconds, and the last one."""

    def __init__(self):
        self.terminal = _in_place(sys.stderr)
        self.shown, self.text, self.printed = -math.inf, "", ""

    def show(self, text: str) -> None:
        self.text = text
        if self.terminal:
            print(f"\r{text}", end="", file=sys.stderr, flush=True)
        elif time.monotonic() - self.shown >= LOG_EVERY:
            self._print()

    def end(self) -> None:
        if self.terminal:
            print(file=sys.stderr)
        elif self.text != self.printed:
            self._print()

    def _print(self) -> None:
        print(self.text, file=sys.stderr, flush=True)
        self.shown, self.printed = time.monotonic(), self.text
