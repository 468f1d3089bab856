"""The `smsdem` command (also `python -m smsdem`): one module a family of commands (cutting,
lab), their shared parts in common."""

from __future__ import annotations

import argparse
import re
import signal
import sys
import threading
import warnings

from .. import __version__
from ..errors import show_warning, stop_as_ctrl_c
from .cutting import add_cutting
from .lab import add_calibrate, add_lab


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="smsdem",
        description="Bonded-particle DEM of seafloor massive sulfide rock cut under water pressure.",
    )
    parser.add_argument("--version", action="version", version=f"smsdem {__version__}")
    # Each command's parser sets `run`, a function of the parsed arguments returning the exit code.
    commands = parser.add_subparsers(title="commands", metavar="COMMAND", dest="command")
    add_cutting(commands)
    add_lab(commands)
    add_calibrate(commands)
    return parser


def _command_parser(parser: argparse.ArgumentParser, args) -> argparse.ArgumentParser:
    """The parser of the innermost command `args` were parsed for (`smsdem lab ucs`'s for it)."""
    for action in parser._actions:  # argparse keeps its subcommands only there
        if isinstance(action, argparse._SubParsersAction) and getattr(args, action.dest, None) in action.choices:
            return _command_parser(action.choices[getattr(args, action.dest)], args)
    return parser


def _glued(argv: list[str]) -> list[str]:
    """`argv` with `--option -5MPa` as `--option=-5MPa`. argparse takes a value that starts with a
    dash for an option, unless it is a bare negative number, and says only that the option
    expected one argument; glued, the value reaches its own check, which says what is wrong."""
    out: list[str] = []
    for k, token in enumerate(argv):
        if token == "--":  # the rest is positional, as the user said
            return out + argv[k:]
        if out and out[-1].startswith("--") and "=" not in out[-1] and re.match(r"-\.?\d", token):
            out[-1] = f"{out[-1]}={token}"
        else:
            out.append(token)
    return out


def main(argv: list[str] | None = None) -> int:
    parser = build_parser()
    with warnings.catch_warnings():
        warnings.showwarning = show_warning  # a rock file read as an option warns as the run does
        args, unknown = parser.parse_known_args(_glued(sys.argv[1:] if argv is None else argv))
    if unknown:
        # The command's own usage, with its options, not the top level's list of commands.
        _command_parser(parser, args).error(f"unrecognized arguments: {' '.join(unknown)}")
    run = getattr(args, "run", None)
    if run is None:
        parser.print_help(sys.stdout)
        return 0
    command = " ".join(filter(None, (args.command, getattr(args, "test", None))))
    # A batch scheduler's (SLURM's) polite kill stops a run as Ctrl-C does.
    terminate = signal.signal(signal.SIGTERM, stop_as_ctrl_c) if threading.current_thread() is threading.main_thread() else None
    try:
        with warnings.catch_warnings():
            warnings.showwarning = show_warning
            return run(args)
    except ValueError as e:
        # A value refused (the error names it and its unit; a cut's, at the latest when its
        # simulation is built, before any step): one line, as argparse's own refusals.
        raise SystemExit(f"smsdem {command}: {e}") from None
    except OSError as e:  # a full disk, a folder taken away mid-run: the file and why, not a traceback
        raise SystemExit(f"smsdem {command}: {e.filename}: {e.strerror}" if e.filename else f"smsdem {command}: {e}") from None
    except KeyboardInterrupt:
        # Where no run saves what it recorded: in the packing, or a second Ctrl-C while it saves.
        print(f"smsdem {command}: stopped; nothing more was saved", file=sys.stderr)
        return 130
    finally:
        if terminate is not None:
            signal.signal(signal.SIGTERM, terminate)
