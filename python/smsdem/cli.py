"""The `smsdem` command (also `python -m smsdem`)."""

from __future__ import annotations

import argparse
import sys

from . import __version__


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="smsdem",
        description="Bonded-particle DEM of seafloor massive sulfide rock cut under water pressure.",
    )
    parser.add_argument("--version", action="version", version=f"smsdem {__version__}")
    # Each command's parser sets `run`, a function of the parsed arguments returning the exit code.
    parser.add_subparsers(title="commands", metavar="COMMAND")
    return parser


def main(argv: list[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    run = getattr(args, "run", None)
    if run is None:
        parser.print_help(sys.stdout)
        return 0
    return run(args)
